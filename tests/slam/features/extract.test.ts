import { describe, expect, it } from 'vitest';
import { extractFeatures, scanPoints } from '../../../src/slam/features/extract.js';
import { fitLine, addPoints, emptyMoments } from '../../../src/slam/features/tls.js';
import { Rng } from '../../../src/core/rng.js';
import { castScan, ROOM } from '../seed/room.js';

const deg = (r: number): number => (r * 180) / Math.PI;

describe('extractFeatures', () => {
  it('finds the four walls of an empty room with the right lines', () => {
    const walls = ROOM.slice(0, 4);
    const scan = castScan(walls, { x: 0.3, y: -0.4, theta: 0 }, 360, 0.005, new Rng(3));
    const f = extractFeatures(scan);
    expect(f.segments).toHaveLength(4);
    // Robot at (0.3, −0.4): walls at x = 3 and −3, y = 2 and −2 → ρ = 2.7, 3.3, 2.4, 1.6.
    const rhoByAngle = new Map(f.segments.map((s) => [(Math.round(deg(s.theta)) + 360) % 360, s.rho]));
    expect([...rhoByAngle.keys()].sort((x, y) => x - y)).toEqual([0, 90, 180, 270]);
    expect(rhoByAngle.get(0)).toBeCloseTo(2.7, 1);
    expect(rhoByAngle.get(180)).toBeCloseTo(3.3, 1);
    expect(rhoByAngle.get(90)).toBeCloseTo(2.4, 1);
    expect(rhoByAngle.get(270)).toBeCloseTo(1.6, 1);
    for (const s of f.segments) expect(s.rms).toBeLessThan(0.01);
  });

  it('returns each stage as data: clusters, splits at corners, raw and final segments', () => {
    const scan = castScan(ROOM, { x: -1.5, y: -0.5, theta: 0.3 }, 360);
    const f = extractFeatures(scan);
    expect(f.clusters.length).toBeGreaterThanOrEqual(2); // room walls + the pillar
    for (const c of f.clusters) expect(c.end).toBeGreaterThan(c.start);
    expect(f.splits.length).toBeGreaterThanOrEqual(f.clusters.length * 2);
    expect(f.rawSegments.length).toBeGreaterThanOrEqual(f.segments.length);
    // Every final segment lies on one of the room's walls (within a couple of cm).
    const c = Math.cos(0.3), s = Math.sin(0.3);
    for (const seg of f.segments) {
      const ends = [[seg.x1, seg.y1], [seg.x2, seg.y2]].map(([x, y]) => [-1.5 + c * x! - s * y!, -0.5 + s * x! + c * y!]);
      const onWall = ROOM.some((w) => ends.every(([x, y]) => {
        const dx = w.x2 - w.x1, dy = w.y2 - w.y1;
        return Math.abs(dx * (y! - w.y1) - dy * (x! - w.x1)) / Math.hypot(dx, dy) < 0.02;
      }));
      expect(onWall).toBe(true);
    }
  });

  it('merges two collinear pieces split by noise into one wall and drops short bits', () => {
    const walls = [{ x1: 2, y1: -3, x2: 2, y2: 3 }, { x1: 1.0, y1: 1.0, x2: 1.1, y2: 1.0 }];
    const scan = castScan(walls, { x: 0, y: 0, theta: 0 }, 360, 0, undefined, Math.PI, -Math.PI / 2);
    const f = extractFeatures(scan, { splitThresholdM: 0.0005, mergeAngleRad: 0.05 });
    const long = f.segments.filter((s) => Math.hypot(s.x2 - s.x1, s.y2 - s.y1) > 1);
    expect(long).toHaveLength(1);
    expect(f.segments.every((s) => Math.hypot(s.x2 - s.x1, s.y2 - s.y1) >= 0.3)).toBe(true);
  });

  it('starts a full-circle scan at a gap so no cluster crosses the seam', () => {
    // A wall behind the robot spans the seam at ±180°.
    const scan = castScan([{ x1: -2, y1: -1, x2: -2, y2: 1 }], { x: 0, y: 0, theta: 0 }, 360);
    const p = scanPoints(scan);
    const f = extractFeatures(scan);
    expect(f.clusters).toHaveLength(1);
    expect(f.segments).toHaveLength(1);
    expect(p.beams.length).toBe(f.points.length / 2);
  });
});

describe('fitLine (total least squares)', () => {
  it('fits a vertical line, where y = m·x + a would fail', () => {
    const xy = Float64Array.from([2, 0, 2, 1, 2, 2, 2, 3]);
    const f = fitLine(addPoints(emptyMoments(), xy, 0, 4));
    expect(Math.abs(Math.cos(f.theta))).toBeCloseTo(1, 9);
    expect(f.rho).toBeCloseTo(2, 9);
    expect(f.rms).toBeCloseTo(0, 9);
  });
});
