import { describe, expect, it } from 'vitest';
import type { Point2, Pose2 } from '../../src/core/pose.js';
import type { Scan } from '../../src/core/types.js';
import { pathBlocked } from '../../src/planner/path-blocked.js';

const BEAMS = 3600;

/** A scan from `pose` with one return at each world point (the other beams see nothing). */
function scanSeeing(pose: Pose2, world: Point2[]): Scan {
  const ranges = new Float32Array(BEAMS).fill(Infinity);
  for (const p of world) {
    const dx = p.x - pose.x, dy = p.y - pose.y;
    let a = Math.atan2(dy, dx) - pose.theta;
    a = ((a % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI);
    const i = Math.round((a / (2 * Math.PI)) * BEAMS) % BEAMS;
    // The beam's own angle, so the return lies exactly where asked along it.
    ranges[i] = Math.hypot(dx, dy);
  }
  return { stamp: 0, angleMin: 0, angleIncrement: (2 * Math.PI) / BEAMS, rangeMin: 0.05, rangeMax: 30, ranges };
}

const R = 0.1;
const straight = (x0: number, y0: number, n: number): Point2[] => Array.from({ length: n }, (_, k) => ({ x: x0 + k, y: y0 }));

describe('pathBlocked', () => {
  it('a return on the path ahead blocks it; one beside it by more than the radius does not', () => {
    const pose = { x: 5, y: 3, theta: 0.3 };
    const path = straight(5, 3, 5);
    const on = (x: number, dy = 0) => pathBlocked(pose, scanSeeing(pose, [{ x, y: 3 + dy }]), path, 0, R, 3);
    expect(on(6.5)).toBe(true);
    expect(on(6.5, 0.09)).toBe(true);
    expect(on(6.5, -0.09)).toBe(true);
    expect(on(6.5, 0.12)).toBe(false);
    expect(on(6.5, -0.3)).toBe(false);
    expect(pathBlocked(pose, scanSeeing(pose, []), path, 0, R, 3)).toBe(false);
  });

  it('a return exactly at the radius does not block (within means closer)', () => {
    // Binary-exact numbers: the return 0.125 m beyond the end of a 1 m stretch, radius 0.125 m.
    const pose = { x: 0, y: 0, theta: 0 };
    const path = [{ x: 0, y: 0 }, { x: 1, y: 0 }, { x: 2, y: 0 }];
    const ranges = new Float32Array(BEAMS).fill(Infinity);
    ranges[0] = 1.125;
    const scan: Scan = { stamp: 0, angleMin: 0, angleIncrement: (2 * Math.PI) / BEAMS, rangeMin: 0.05, rangeMax: 30, ranges };
    expect(pathBlocked(pose, scan, path, 0, 0.125, 1)).toBe(false);
    expect(pathBlocked(pose, scan, path, 0, 0.126, 1)).toBe(true);
  });

  it('needs a path of two points at least', () => {
    const pose = { x: 0, y: 0, theta: 0 };
    const scan = scanSeeing(pose, [{ x: 0.5, y: 0 }]);
    expect(pathBlocked(pose, scan, [{ x: 0, y: 0 }], 0, R, 3)).toBe(false);
    expect(pathBlocked(pose, scan, [], 0, R, 3)).toBe(false);
    expect(pathBlocked(pose, scan, [{ x: 0, y: 0 }, { x: 1, y: 0 }], 0, R, 3)).toBe(true);
  });

  it('looks only `lookahead` metres along the path, the last segment cut there', () => {
    const pose = { x: 5, y: 3, theta: 0 };
    const path = straight(5, 3, 6);
    const at = (x: number) => pathBlocked(pose, scanSeeing(pose, [{ x, y: 3 }]), path, 0, R, 2.5);
    expect(at(7.3)).toBe(true);
    // Beyond the cut but within the radius of its end: still blocking (the scan is read out to lookahead + radius).
    expect(at(7.55)).toBe(true);
    expect(at(7.7)).toBe(false);
    expect(at(8.5)).toBe(false);
  });

  it('cuts a path that turns back at `lookahead` along it, though its far part passes near the robot', () => {
    // Out 1 m, across 1 m, back along a 2 m side: 2.5 m along, the cut falls 0.5 m into that side.
    const pose = { x: 0, y: 0, theta: 0 };
    const along = [{ x: 0, y: 0 }, { x: 1, y: 0 }, { x: 1, y: 1 }, { x: -1, y: 1 }, { x: -1, y: 2 }];
    const at = (p: Point2, lookahead = 2.5) => pathBlocked(pose, scanSeeing(pose, [p]), along, 0, R, lookahead);
    expect(at({ x: 0.7, y: 1 })).toBe(true);
    // 2.8 m along the path, 1 m from the robot.
    expect(at({ x: 0.2, y: 1 })).toBe(false);
    expect(at({ x: 0.2, y: 1 }, 2.9)).toBe(true);
    // Nothing of the path after the cut counts.
    expect(at({ x: -1, y: 0.3 })).toBe(false);
    expect(at({ x: -1, y: 1.5 })).toBe(false);
    // The same turned a quarter: the side cut runs along y.
    const up = [{ x: 0, y: 0 }, { x: 0, y: 1 }, { x: 1, y: 1 }, { x: 1, y: -1 }, { x: 2, y: -1 }];
    const atUp = (p: Point2) => pathBlocked(pose, scanSeeing(pose, [p]), up, 0, R, 2.5);
    expect(atUp({ x: 1, y: 0.6 })).toBe(true);
    expect(atUp({ x: 1, y: 0.2 })).toBe(false);
    expect(atUp({ x: 1, y: -0.5 })).toBe(false);
  });

  it('follows the path round its corners, from where the robot is', () => {
    // Off the path by 0.5 m: the stretch runs from the robot to the next point, then along the path.
    const pose = { x: 1, y: 0.5, theta: 0 };
    const path = [{ x: 0, y: 0 }, { x: 2, y: 0 }, { x: 2, y: 2 }, { x: 4, y: 2 }];
    const blocked = (p: Point2) => pathBlocked(pose, scanSeeing(pose, [p]), path, 0, R, 10);
    expect(blocked({ x: 1.5, y: 0.25 })).toBe(true);
    expect(blocked({ x: 2, y: 1.2 })).toBe(true);
    expect(blocked({ x: 3.4, y: 2 })).toBe(true);
    // The straight line from the robot to the last point is not the path.
    expect(blocked({ x: 2.5, y: 1.25 })).toBe(false);
    // Nor is the part behind: from (0, 0) to (1, 0) the robot has done.
    expect(blocked({ x: 0.4, y: 0 })).toBe(false);
  });

  it('starts at the segment the robot is on, not at the path start', () => {
    const path = straight(0, 0, 5);
    const pose = { x: 2.2, y: 0, theta: 0 };
    const blocked = (x: number) => pathBlocked(pose, scanSeeing(pose, [{ x, y: 0 }]), path, 2, R, 5);
    expect(blocked(3.4)).toBe(true);
    expect(blocked(1.2)).toBe(false);
    expect(blocked(0.5)).toBe(false);
  });

  it('any one return of many blocks it', () => {
    const pose = { x: 0, y: 0, theta: 0 };
    const path = straight(0, 0, 4);
    const clutter = [{ x: 1, y: 1 }, { x: -1, y: -1 }, { x: 2, y: -0.5 }, { x: 0.5, y: 2 }];
    expect(pathBlocked(pose, scanSeeing(pose, clutter), path, 0, R, 3)).toBe(false);
    expect(pathBlocked(pose, scanSeeing(pose, [...clutter, { x: 2.5, y: 0.05 }]), path, 0, R, 3)).toBe(true);
    expect(pathBlocked(pose, scanSeeing(pose, [{ x: 1.5, y: 0.05 }, ...clutter]), path, 0, R, 3)).toBe(true);
  });
});
