/**
 * purePursuit: where the lookahead point lies on the path, which segment the robot is on, and
 * the command: the arc κ = 2·y/L² through the point, the turn on the spot beyond rotateInPlace
 * (its bound inclusive of driving), and the three speed limits (heading error, the arc's turn
 * rate, stopping at the end or at a vertex). Expectations are worked out from those rules.
 */
import { describe, expect, it } from 'vitest';
import { DEFAULT_PURE_PURSUIT, purePursuit, type PurePursuitOptions } from '../../src/planner/pure-pursuit.js';
import { DEFAULT_ROBOT } from '../../src/core/params.js';
import type { Point2 } from '../../src/core/pose.js';

const robot = { ...DEFAULT_ROBOT, maxWheelSpeed: 0.3, maxWheelAccel: 0.5 };
const o: PurePursuitOptions = { ...DEFAULT_PURE_PURSUIT };
const line = (...xy: number[]): Point2[] => {
  const out: Point2[] = [];
  for (let k = 0; k < xy.length; k += 2) out.push({ x: xy[k]!, y: xy[k + 1]! });
  return out;
};
/** The stopping limit: 0.8 of the speed that stops in d at maxWheelAccel. */
const stopV = (d: number): number => 0.8 * Math.sqrt(2 * robot.maxWheelAccel * d);

describe('purePursuit: the lookahead point and the segment', () => {
  it('on a straight path: the point a lookahead ahead, full speed straight on', () => {
    const r = purePursuit({ x: 0, y: 0, theta: 0 }, line(0, 0, 5, 0), 0, robot, o);
    expect(r.target.x).toBeCloseTo(0.35, 12);
    expect(r.target.y).toBe(0);
    expect(r).toMatchObject({ v: 0.3, w: 0, segment: 0, crossTrack: 0, remaining: 5 });
  });

  it('the lookahead carries over a vertex onto the next segment, and the remaining length counts from the projection', () => {
    // Robot at x = 0.1 on the first leg (0.2 m long); 0.1 m to the corner, then 0.25 m up the second leg.
    const r = purePursuit({ x: 0.1, y: 0, theta: 0 }, line(0, 0, 0.2, 0, 0.2, 1, 1, 1), 0, robot, o);
    expect(r.target.x).toBeCloseTo(0.2, 12);
    expect(r.target.y).toBeCloseTo(0.25, 12);
    expect(r.remaining).toBeCloseTo(0.1 + 1 + 0.8, 12);
    expect(r.segment).toBe(0);
  });

  it('past the end of the path the point is the last vertex', () => {
    const r = purePursuit({ x: 0, y: 0, theta: 0 }, line(0, 0, 0.05, 0, 0.1, 0), 0, robot, o);
    expect(r.target).toEqual({ x: 0.1, y: 0 });
    expect(r.remaining).toBeCloseTo(0.1, 12);
    // The stopping limit, 0.1 m left: below the top speed.
    expect(r.v).toBeCloseTo(stopV(0.1), 12);
  });

  it('skips zero-length segments', () => {
    const r = purePursuit({ x: 0, y: 0, theta: 0 }, line(0, 0, 0, 0, 1, 0), 0, robot, o);
    expect(r.target.x).toBeCloseTo(0.35, 12);
    expect(r.remaining).toBeCloseTo(1, 12);
    // On the tie between the empty segment and the next (both 0 away) the earlier one is reported.
    expect(r.segment).toBe(0);
  });

  it('projects on a slanted segment: the distance across it and the length left along it', () => {
    // The segment (0, 0)–(0.8, 0.6), 1 m long; the robot 0.1 m to its left at its middle.
    const r = purePursuit({ x: 0.4 - 0.06, y: 0.3 + 0.08, theta: Math.atan2(0.6, 0.8) }, line(0, 0, 0.8, 0.6), 0, robot, o);
    expect(r.crossTrack).toBeCloseTo(0.1, 12);
    expect(r.remaining).toBeCloseTo(0.5, 12);
    expect(r.target.x).toBeCloseTo(0.8 * 0.85, 12);
    expect(r.target.y).toBeCloseTo(0.6 * 0.85, 12);
  });

  it('projects the robot on the nearest segment from fromSegment on, no more than 8 segments ahead', () => {
    // Twelve 0.1 m segments along x; the robot at x = 1.05.
    const xs: number[] = [];
    for (let k = 0; k <= 12; k++) xs.push(k / 10, 0);
    const path = line(...xs);
    const pose = { x: 1.05, y: 0.03, theta: 0 };
    // From 5: segments 5 … 12 are searched: on segment 10, 3 cm off.
    const near = purePursuit(pose, path, 5, robot, o);
    expect(near.segment).toBe(10);
    expect(near.crossTrack).toBeCloseTo(0.03, 12);
    expect(near.remaining).toBeCloseTo(0.15, 12);
    // From 0: only segments 0 … 8: the end of segment 8 (x = 0.9) is the nearest.
    const far = purePursuit(pose, path, 0, robot, o);
    expect(far.segment).toBe(8);
    expect(far.crossTrack).toBeCloseTo(Math.hypot(0.15, 0.03), 12);
    // fromSegment beyond the path is the last segment; below 0 is the first.
    expect(purePursuit(pose, path, 40, robot, o).segment).toBe(11);
    expect(purePursuit({ x: 0.05, y: 0, theta: 0 }, path, -3, robot, o).segment).toBe(0);
  });

  it('never projects behind the start or beyond the end of a segment', () => {
    // Behind the start: the distance to the first vertex.
    const behind = purePursuit({ x: -0.3, y: 0.4, theta: 0 }, line(0, 0, 1, 0), 0, robot, o);
    expect(behind.crossTrack).toBeCloseTo(0.5, 12);
    expect(behind.remaining).toBeCloseTo(1, 12);
    // Beyond the end: the distance to the last vertex, nothing remaining.
    const beyond = purePursuit({ x: 1.3, y: -0.4, theta: Math.PI }, line(0, 0, 1, 0), 0, robot, o);
    expect(beyond.crossTrack).toBeCloseTo(0.5, 12);
    expect(beyond.remaining).toBeCloseTo(0, 12);
    expect(beyond.v).toBe(0);
  });

  it('a one-point path: straight for the point, its distance the remaining length', () => {
    const r = purePursuit({ x: 0.5, y: 0, theta: 0 }, line(0.52, 0), 3, robot, o);
    expect(r).toMatchObject({ w: 0, segment: 0, crossTrack: 0, target: { x: 0.52, y: 0 } });
    expect(r.remaining).toBeCloseTo(0.02, 12);
    expect(r.v).toBeCloseTo(stopV(0.02), 12);
  });

  it('at the target itself: stands still', () => {
    const r = purePursuit({ x: 1, y: 0, theta: 0 }, line(0, 0, 1, 0), 0, robot, o);
    expect(r.v).toBe(0);
    expect(r.w).toBe(0);
  });
});

describe('purePursuit: the command', () => {
  it('off the path to the left: an arc to the right, κ = 2y/L², slowed by the heading error', () => {
    const r = purePursuit({ x: 0, y: 0.1, theta: 0 }, line(0, 0, 5, 0), 0, robot, o);
    // The point (0.35, 0) seen from (0, 0.1): x 0.35, y −0.1 in the robot's frame.
    const kappa = (2 * -0.1) / (0.35 * 0.35 + 0.01);
    const alpha = Math.atan2(-0.1, 0.35);
    const v = 0.3 * (1 - (0.7 * Math.abs(alpha)) / (Math.PI / 4));
    expect(r.crossTrack).toBeCloseTo(0.1, 12);
    expect(r.v).toBeCloseTo(v, 12);
    expect(r.w).toBeCloseTo(kappa * v, 12);
    expect(r.w).toBeLessThan(0);
    // The mirror image: to the left.
    const m = purePursuit({ x: 0, y: -0.1, theta: 0 }, line(0, 0, 5, 0), 0, robot, o);
    expect(m.v).toBeCloseTo(v, 12);
    expect(m.w).toBeCloseTo(-kappa * v, 12);
  });

  it('the heading counts: facing 90° left of a path along x, the point lies to the right', () => {
    const r = purePursuit({ x: 0, y: 0, theta: Math.PI / 2 }, line(0, 0, 5, 0), 0, robot, o);
    expect(r.v).toBe(0);
    expect(r.w).toBe(-1.5);
  });

  it('turns on the spot beyond rotateInPlace, at turnGain × the error up to maxAngular', () => {
    const up = purePursuit({ x: 0, y: 0, theta: 0 }, line(0, 0, 0, 5), 0, robot, o);
    expect(up).toMatchObject({ v: 0, w: 1.5 });
    const down = purePursuit({ x: 0, y: 0, theta: 0 }, line(0, 0, 0, -5), 0, robot, o);
    expect(down).toMatchObject({ v: 0, w: -1.5 });
    // rotateInPlace 0.3 rad, a point 0.5 rad off: 2.5 · 0.5 = 1.25, under the cap.
    const a = 0.5;
    const r = purePursuit({ x: 0, y: 0, theta: 0 }, line(0, 0, 5 * Math.cos(a), 5 * Math.sin(a)), 0, robot, { ...o, rotateInPlace: 0.3 });
    expect(r.v).toBe(0);
    expect(r.w).toBeCloseTo(1.25, 12);
  });

  it('a point exactly rotateInPlace off the heading: drives (at 0.3 of the top speed), does not turn on the spot', () => {
    // The diagonal: the point at equal x and y, atan2 exactly π/4.
    const r = purePursuit({ x: 0, y: 0, theta: 0 }, line(0, 0, 1, 1), 0, robot, o);
    expect(r.target.x).toBe(r.target.y);
    expect(r.v).toBeCloseTo(0.3 * 0.3, 12);
    const kappa = 1 / r.target.x;
    expect(r.w).toBeCloseTo(kappa * 0.09, 12);
  });

  it('a tight arc: slowed so the turn rate stays within maxAngular', () => {
    const r = purePursuit({ x: 0, y: 0.1, theta: 0 }, line(0, 0, 5, 0), 0, robot, { ...o, maxAngular: 0.2 });
    const kappa = (2 * -0.1) / (0.35 * 0.35 + 0.01);
    expect(r.v).toBeCloseTo(0.2 / Math.abs(kappa), 12);
    expect(r.w).toBeCloseTo(-0.2, 12);
  });

  it('the top speed is the lower of maxLinear and the wheels', () => {
    expect(purePursuit({ x: 0, y: 0, theta: 0 }, line(0, 0, 5, 0), 0, robot, { ...o, maxLinear: 0.5 }).v).toBe(0.3);
    expect(purePursuit({ x: 0, y: 0, theta: 0 }, line(0, 0, 5, 0), 0, robot, { ...o, maxLinear: 0.2 }).v).toBe(0.2);
  });
});

describe('purePursuit: stopping at vertices', () => {
  const stop: PurePursuitOptions = { ...o, stopAtVertices: true };
  const corner = line(0, 0, 0.2, 0, 0.2, 1);

  it('looks no farther than the vertex and slows to stop there', () => {
    const r = purePursuit({ x: 0.1, y: 0, theta: 0 }, corner, 0, robot, stop);
    expect(r.target).toEqual({ x: 0.2, y: 0 });
    expect(r.v).toBeCloseTo(stopV(0.1), 12);
    expect(r.w).toBe(0);
    // The remaining length is still the whole path's.
    expect(r.remaining).toBeCloseTo(1.1, 12);
    // Without the option it cuts the corner: the point up the second leg, far to the left: a turn on the spot.
    expect(purePursuit({ x: 0.1, y: 0, theta: 0 }, corner, 0, robot, o).v).toBe(0);
  });

  it('on a long segment: the point a lookahead ahead, slowing for the vertex at its end', () => {
    const r = purePursuit({ x: 0, y: 0, theta: 0 }, line(0, 0, 0.6, 0, 0.6, 1), 0, robot, stop);
    expect(r.target.x).toBeCloseTo(0.35, 12);
    expect(r.v).toBeCloseTo(Math.min(0.3, stopV(0.6)), 12);
    // A 5 cm lookahead, 10 cm short of the vertex: the point 5 cm on, the speed the one that stops in 10 cm.
    const short = { ...stop, lookahead: 0.05 };
    const near = purePursuit({ x: 0.8, y: 0, theta: 0 }, line(0, 0, 0.9, 0, 0.9, 1), 0, robot, short);
    expect(near.target.x).toBeCloseTo(0.85, 12);
    expect(near.v).toBeCloseTo(stopV(0.1), 12);
    // Without stopping at vertices, only the path's end (1.1 m on) limits it.
    expect(purePursuit({ x: 0.8, y: 0, theta: 0 }, line(0, 0, 0.9, 0, 0.9, 1), 0, robot, { ...short, stopAtVertices: false }).v).toBe(0.3);
  });

  it('a vertex within 2 cm (inclusive) is passed: the next segment is followed from it', () => {
    // Exactly 2 cm short of the corner (0.2, 0), below it.
    const r = purePursuit({ x: 0.2, y: -0.02, theta: Math.PI / 2 }, corner, 0, robot, stop);
    expect(r.segment).toBe(1);
    expect(r.crossTrack).toBeCloseTo(0.02, 12);
    expect(r.target.x).toBeCloseTo(0.2, 12);
    expect(r.target.y).toBeCloseTo(0.35, 12);
    expect(r.v).toBeGreaterThan(0);
    // Without the option the vertex is not passed: the segment stays the first.
    expect(purePursuit({ x: 0.2, y: -0.02, theta: Math.PI / 2 }, corner, 0, robot, o).segment).toBe(0);
    // 2.1 cm short: still the first segment, stopping at the corner.
    const before = purePursuit({ x: 0.2, y: -0.021, theta: Math.PI / 2 }, corner, 0, robot, stop);
    expect(before.segment).toBe(0);
    expect(before.target).toEqual({ x: 0.2, y: 0 });
  });

  it('passes several vertices within 2 cm at once, but never the last segment', () => {
    const path = line(0, 0, 0.2, 0, 0.21, 0, 0.21, 1);
    const r = purePursuit({ x: 0.205, y: 0, theta: Math.PI / 2 }, path, 0, robot, stop);
    expect(r.segment).toBe(2);
    expect(r.crossTrack).toBeCloseTo(0.005, 12);
    // At the end of a two-segment path, on its last vertex's doorstep: the last segment stays.
    const end = purePursuit({ x: 0.2, y: 0.99, theta: Math.PI / 2 }, corner, 1, robot, stop);
    expect(end.segment).toBe(1);
  });
});

describe('purePursuit: the frame does not matter', () => {
  /** A rigid motion: turned by 0.9 rad, moved by (3, −2). */
  const T = (p: Point2): Point2 => ({ x: 3 + Math.cos(0.9) * p.x - Math.sin(0.9) * p.y, y: -2 + Math.sin(0.9) * p.x + Math.cos(0.9) * p.y });
  const cases: [string, { x: number; y: number; theta: number }, Point2[], number, PurePursuitOptions?][] = [
    ['off a straight path, turned', { x: 0.4, y: 0.12, theta: 0.3 }, line(0, 0, 5, 0), 0],
    ['across a corner', { x: 0.1, y: -0.03, theta: 0 }, line(0, 0, 0.2, 0, 0.2, 1, 1, 1), 0],
    ['past the second vertex of a zigzag', { x: 1.05, y: 0.9, theta: 1.2 }, line(0, 0, 1, 0, 1, 1, 2, 1.5, 2, 3), 1],
    ['near the end', { x: 1.9, y: 0.02, theta: -0.1 }, line(0, 0, 1, 0, 2, 0.05), 0],
    ['behind the start, facing away', { x: -0.3, y: 0.2, theta: 2.8 }, line(0, 0, 0.5, 0.5, 1.5, 0.5), 0],
    ['a path of one point', { x: 0.3, y: 0.1, theta: 0.2 }, line(1, 0.5), 0],
    ['stopping at vertices, one just reached', { x: 0.99, y: 0.008, theta: 0.4 }, line(0, 0, 1, 0, 1.3, 1, 2, 1.2), 0, { ...o, stopAtVertices: true }],
    ['stopping at vertices, between them', { x: 0.5, y: -0.04, theta: 0.1 }, line(0, 0, 1, 0.1, 1.3, 1), 0, { ...o, stopAtVertices: true }],
  ];
  for (const [name, pose, path, from, opts = o] of cases) {
    it(`${name}: moved and turned with the path, the same command, segment and distances`, () => {
      const a = purePursuit(pose, path, from, robot, opts);
      const p = T(pose);
      const b = purePursuit({ ...p, theta: pose.theta + 0.9 }, path.map(T), from, robot, opts);
      expect(b.v).toBeCloseTo(a.v, 9);
      expect(b.w).toBeCloseTo(a.w, 9);
      expect(b.segment).toBe(a.segment);
      expect(b.crossTrack).toBeCloseTo(a.crossTrack, 9);
      expect(b.remaining).toBeCloseTo(a.remaining, 9);
      const t = T(a.target);
      expect(b.target.x).toBeCloseTo(t.x, 9);
      expect(b.target.y).toBeCloseTo(t.y, 9);
    });
  }
});
