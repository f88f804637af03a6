import fc from 'fast-check';
import { makeScene, type SceneSpec } from '../../src/scene/defaults.js';
import type { Scene, Wall } from '../../src/scene/types.js';

/** A square room of half-size h centred on the origin. */
export function squareRoom(h: number): Wall[] {
  return [
    [-h, -h, h, -h],
    [h, -h, h, h],
    [h, h, -h, h],
    [-h, h, -h, -h],
  ];
}

/** A complete scene from walls plus any scene fields (noise off unless given). */
export function testScene(walls: Wall[], extra: Partial<SceneSpec> = {}): Scene {
  return makeScene({
    walls,
    start: { x: 0, y: 0, theta: 0 },
    goal: { x: 0.5, y: 0 },
    noise: { lidar: { model: 'none' }, odometry: { model: 'none' } },
    ...extra,
  });
}

/**
 * A real number spread evenly over [min, max] (10⁶ steps). fc.double draws uniformly over
 * float bit patterns, so ~90 % of its values are tiny (|x| < 1e-3): useless for geometry.
 */
export function real(min: number, max: number): fc.Arbitrary<number> {
  return fc.integer({ min: 0, max: 1_000_000 }).map((k) => min + ((max - min) * k) / 1_000_000);
}
