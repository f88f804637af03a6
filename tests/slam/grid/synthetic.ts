/**
 * A tiny ray caster for GridSlam tests: walls as segments, scans as ROS-like Scans.
 * (Kept local so these tests don't depend on the simulator's evolving API.)
 */
import { Rng } from '../../../src/core/rng.js';
import type { Pose2 } from '../../../src/core/pose.js';
import type { Scan } from '../../../src/core/types.js';

export type Wall = [number, number, number, number];

export function box(x0: number, y0: number, x1: number, y1: number): Wall[] {
  return [
    [x0, y0, x1, y0],
    [x1, y0, x1, y1],
    [x1, y1, x0, y1],
    [x0, y1, x0, y0],
  ];
}

export interface CastOptions {
  beams?: number;
  fov?: number;
  rangeMax?: number;
  sigma?: number;
  rng?: Rng;
  stamp?: number;
}

export function castScan(walls: Wall[], p: Pose2, o: CastOptions = {}): Scan {
  const beams = o.beams ?? 360;
  const fov = o.fov ?? 2 * Math.PI;
  const rangeMax = o.rangeMax ?? 6;
  const full = Math.abs(fov - 2 * Math.PI) < 1e-9;
  const angleMin = full ? 0 : -fov / 2;
  const angleIncrement = full ? fov / beams : fov / (beams - 1);
  const ranges = new Float32Array(beams);
  for (let i = 0; i < beams; i++) {
    const a = p.theta + angleMin + i * angleIncrement;
    const dx = Math.cos(a);
    const dy = Math.sin(a);
    let best = Infinity;
    for (const [x1, y1, x2, y2] of walls) {
      const ex = x2 - x1;
      const ey = y2 - y1;
      const den = dx * ey - dy * ex;
      if (Math.abs(den) < 1e-12) continue;
      const qx = x1 - p.x;
      const qy = y1 - p.y;
      const t = (qx * ey - qy * ex) / den;
      const u = (qx * dy - qy * dx) / den;
      if (t > 0 && u >= 0 && u <= 1 && t < best) best = t;
    }
    if (best < rangeMax && o.rng && o.sigma) best += o.rng.gaussian(0, o.sigma);
    ranges[i] = best < rangeMax ? best : NaN;
  }
  return { stamp: o.stamp ?? 0, angleMin, angleIncrement, rangeMin: 0.1, rangeMax, ranges };
}

/** A room with furniture-like clutter, so every direction is constrained. */
export function clutteredRoom(): Wall[] {
  return [
    ...box(-2, -2, 4, 3),
    [0.5, 1.5, 1.5, 1.5],
    [1.5, 1.5, 1.5, 2.2],
    [-1.2, -1.0, -0.6, -1.4],
    [2.5, -1.2, 3.2, -0.5],
    [3.0, 1.0, 3.0, 2.0],
    [-1.5, 1.0, -0.8, 1.0],
  ];
}

/**
 * A corridor along x from 0 to `length`, 2.4 m wide and closed at both ends, with door recesses
 * (0.9 m wide, 0.3 m deep) starting at the given x on the right (y = −1.2) and left (y = 1.2) walls.
 */
export function corridorWithDoors(length: number, right: readonly number[], left: readonly number[]): Wall[] {
  const walls: Wall[] = [[0, -1.2, 0, 1.2], [length, -1.2, length, 1.2]];
  for (const [side, doors] of [[-1.2, right], [1.2, left]] as const) {
    let x = 0;
    const s = Math.sign(side);
    for (const d of doors) {
      walls.push([x, side, d, side], [d, side, d, side + s * 0.3], [d, side + s * 0.3, d + 0.9, side + s * 0.3], [d + 0.9, side + s * 0.3, d + 0.9, side]);
      x = d + 0.9;
    }
    walls.push([x, side, length, side]);
  }
  return walls;
}
