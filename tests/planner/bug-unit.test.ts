/**
 * BugPlanner one step at a time (thesis ch. 7): synthetic scans and poses, no simulator. Each
 * test sets up a geometry (a wall ahead, a corner, a wall alongside) and checks what the robot
 * does with it; expected headings and distances come from that geometry.
 */
import { describe, expect, it } from 'vitest';
import { BugPlanner, DEFAULT_BUG, freeAlong, frontDistance, shortestBearing, sideDistance, type BugOptions } from '../../src/planner/bug.js';
import type { PlannerOutput, SlamMap } from '../../src/core/contracts.js';
import { DEFAULT_ROBOT } from '../../src/core/params.js';
import type { Point2, Pose2 } from '../../src/core/pose.js';
import type { Scan } from '../../src/core/types.js';

const DEG = Math.PI / 180;
/** Wheels fast enough never to be scaled down, so (v, w) read back exactly from a command. */
const ROBOT = { ...DEFAULT_ROBOT, maxWheelSpeed: 100 };
/** bug.ts's documented turn on the spot: 2 rad/s per rad of error, plus 0.1 rad/s so it ends its turn. */
const TURN_GAIN = 2;
const MIN_TURN_RATE = 0.1;
const noMap: SlamMap = { lines: () => [], grid: () => ({ resolution: 0.05, originX: 0, originY: 0, width: 0, height: 0, data: new Int8Array(0) }), version: 0 };

/** A scan of n beams from angleMin, `inc` apart, beam i at range(angle, i). */
function scan(n: number, angleMin: number, inc: number, range: (a: number, i: number) => number): Scan {
  const ranges = new Float32Array(n);
  for (let i = 0; i < n; i++) ranges[i] = range(angleMin + i * inc, i);
  return { stamp: 0, angleMin, angleIncrement: inc, rangeMin: 0.15, rangeMax: 6, ranges };
}

/** The simulator's LDS: 360 beams 1° apart from 0 to 2π (so the right side is at 181°–359°). */
const lds = (range: (a: number) => number): Scan => scan(360, 0, DEG, (a) => range(a));
/** Only the given whole degrees (0..359) return, at the given ranges; the rest are NaN. */
const beams = (at: Record<number, number>): Scan => scan(360, 0, DEG, (_, i) => at[i] ?? NaN);
const EMPTY = beams({});

/** A straight wall whose nearest point is d away at bearing `normal`; NaN past 6 m or where the beam runs parallel. */
function wall(d: number, normal: number): (a: number) => number {
  return (a) => {
    const c = Math.cos(a - normal);
    return c > 1e-3 && d / c <= 6 ? d / c : NaN;
  };
}

/** Several walls at once: the nearest return of each beam. */
function walls(...ws: ((a: number) => number)[]): (a: number) => number {
  return (a) => ws.map((w) => w(a)).reduce((m, r) => (Number.isNaN(m) || r < m ? r : m), NaN);
}

const bug = (o: Partial<BugOptions> = {}): BugPlanner => new BugPlanner({ robot: ROBOT, ...o });
const last = (p: BugPlanner): string => p.log[p.log.length - 1] ?? 'aim';
const pose = (x: number, y: number, theta: number): Pose2 => ({ x, y, theta });
const step = (p: BugPlanner, at: Pose2, s: Scan, goal: Point2): PlannerOutput => p.step({ pose: at, map: noMap, scan: s, goal, time: 0 });

/** The twist of a drive output, and its note after the "bug: <state>: " prefix (which must name the state). */
function twist(p: BugPlanner, out: PlannerOutput): { v: number; w: number; text: string } {
  if (out.kind !== 'drive') throw new Error(`expected drive, got ${out.kind}`);
  const prefix = `bug: ${last(p)}: `;
  expect(out.note?.startsWith(prefix)).toBe(true);
  return { v: (out.cmd.left + out.cmd.right) / 2, w: (out.cmd.right - out.cmd.left) / ROBOT.wheelBase, text: out.note!.slice(prefix.length) };
}

/** Asserts the turn in progress ends at `target`: 0.1 rad short it turns towards it, within the tolerance it follows. */
function expectTurnTo(p: BugPlanner, target: number, goal: Point2): void {
  const t = twist(p, step(p, pose(0, 0, target - 0.1), EMPTY, goal));
  expect(t.v).toBe(0);
  expect(t.w).toBeCloseTo(TURN_GAIN * 0.1 + MIN_TURN_RATE, 6);
  expect(t.text).toMatch(/parallel/);
  step(p, pose(0, 0, target + 2 * DEG), EMPTY, goal);
  expect(last(p)).toBe('follow');
}

/** Sees `s` at pose `at` facing the goal `goal`: the step that turns the obstacle into a turn. */
function block(p: BugPlanner, at: Pose2, s: Scan, goal: Point2): void {
  const t = twist(p, step(p, at, s, goal));
  expect(p.log).toEqual(['go', 'turn']);
  expect([t.v, t.w]).toEqual([0, 0]);
  expect(t.text).toMatch(/obstacle/);
}

describe('frontDistance and freeAlong: the nearest return in a corridor', () => {
  it('a wall square ahead is at its distance; behind the robot, or a missing return, is nothing', () => {
    expect(frontDistance(lds(wall(0.5, 0)), 0.2)).toBeCloseTo(0.5, 6);
    expect(frontDistance(lds(wall(0.5, Math.PI)), 0.2)).toBe(Infinity);
    // NaN, ±Infinity (REP-117's too far / too close) and a zero reading at the sensor are no obstacle.
    expect(frontDistance(beams({ 0: NaN, 1: Infinity, 2: -Infinity, 3: 0 }), 0.2)).toBe(Infinity);
  });
  it('takes the nearest of several returns, whatever their order in the scan', () => {
    const s = beams({ 0: 0.6, 5: 1.0, 355: 0.8 });
    expect(frontDistance(s, 0.2)).toBeCloseTo(0.6, 6);
    expect(frontDistance(beams({ 355: 0.6, 5: 1.0, 0: 0.8 }), 0.2)).toBeCloseTo(0.6 * Math.cos(5 * DEG), 6);
  });
  it('a return exactly at the corridor edge is outside it, just inside counts', () => {
    // Beam 90 is exactly at +π/2: its end point is 0.25 to the side, at x ≈ 0.
    const s = beams({ 90: 0.25 });
    expect(frontDistance(s, 0.25)).toBe(Infinity);
    expect(frontDistance(s, 0.26)).toBeCloseTo(0, 9);
  });
  it('along an oblique bearing: distance along it of a return within the half-width, either side', () => {
    const s = beams({ 50: 2 });
    const along = 2 * Math.cos(5 * DEG); // 5° off a bearing of 45° or 55°, 0.174 m to the side
    expect(freeAlong(s, 45 * DEG, 0.2)).toBeCloseTo(along, 5);
    expect(freeAlong(s, 55 * DEG, 0.2)).toBeCloseTo(along, 5);
    expect(freeAlong(s, 45 * DEG, 0.15)).toBe(Infinity);
    expect(freeAlong(s, -45 * DEG, 0.2)).toBe(Infinity);
    expect(freeAlong(s, (50 - 180) * DEG, 0.2)).toBe(Infinity);
  });
});

describe('sideDistance and shortestBearing', () => {
  it('side distance: nearest return within the sector around ±90°, right side at 270° of a 0..2π scan', () => {
    const s = beams({ 0: 0.2, 80: 0.5, 90: 0.7, 100: 0.6, 120: 0.3, 255: 0.45, 270: 0.4, 280: 0.6, 300: 0.1 });
    expect(sideDistance(s, 1, 20 * DEG)).toBe(0.5);
    expect(sideDistance(s, -1, 20 * DEG)).toBeCloseTo(0.4, 6);
    expect(sideDistance(s, 1, 5 * DEG)).toBeCloseTo(0.7, 6);
  });
  it('side distance: the sector edge counts; non-finite returns are ignored', () => {
    // Beams exactly π/4 apart: beam 1 is at π/4, exactly one sector (π/4) from +90°.
    const s = scan(8, 0, Math.PI / 4, (_, i) => [NaN, 0.5, -Infinity, Infinity, NaN, NaN, NaN, NaN][i]!);
    expect(sideDistance(s, 1, Math.PI / 4)).toBe(0.5);
    expect(sideDistance(s, 1, Math.PI / 4 - 1e-9)).toBe(Infinity);
  });
  it('shortest bearing is wrapped to ±π on a 0..2π scan and looks only within its sector', () => {
    const s = beams({ 10: 0.9, 120: 0.2, 330: 0.5, 340: 0.7 });
    expect(shortestBearing(s, 50 * DEG)).toBeCloseTo(-30 * DEG, 9);
    expect(shortestBearing(s)).toBeCloseTo(120 * DEG, 9);
  });
  it('shortest bearing: the sector edge counts; non-finite returns are ignored', () => {
    const s = scan(8, 0, Math.PI / 4, (_, i) => [-Infinity, 0.5, 0.3, Infinity, NaN, NaN, NaN, NaN][i]!);
    expect(shortestBearing(s, Math.PI / 4)).toBe(Math.PI / 4);
  });
});

describe('BugPlanner: the goal', () => {
  it("is named 'bug', the name a mission selects it by and its result records", () => {
    expect(new BugPlanner().name).toBe('bug');
  });
  it('is done within the goal tolerance, the bound included, wherever the robot is', () => {
    expect(step(bug({ goalTolerance: 0.5 }), pose(2, -1, 0), EMPTY, { x: 2.5, y: -1 }).kind).toBe('done');
    expect(step(bug({ goalTolerance: 0.5 }), pose(2, -1, 0), EMPTY, { x: 2, y: -0.5 }).kind).toBe('done');
    expect(step(bug({ goalTolerance: 0.5 }), pose(2, -1, 0), EMPTY, { x: 2.5, y: -0.99 }).kind).toBe('drive');
  });
  it('aims on the spot: full turn rate far off, slower near, towards the goal side', () => {
    const left = bug();
    const t = twist(left, step(left, pose(1, 1, 0), EMPTY, { x: 0, y: 2 })); // 135° to the left
    expect([t.v, t.w]).toEqual([0, DEFAULT_BUG.turnRate]);
    expect(t.text).toMatch(/goal/);
    const right = bug();
    const err = -0.3; // goal 0.3 rad to the right, beyond the 3 tolerances (9°) that count as aimed
    const r = twist(right, step(right, pose(1, 1, 0), EMPTY, { x: 1 + 2 * Math.cos(err), y: 1 + 2 * Math.sin(err) }));
    expect(r.v).toBe(0);
    expect(r.w).toBeCloseTo(TURN_GAIN * err, 9);
    expect(last(right)).toBe('aim');
  });
  it('counts as aimed within three turn tolerances of the goal bearing, the bound included', () => {
    const at = bug({ turnTolerance: 0.25 });
    expect(twist(at, step(at, pose(0, 0, -0.75), EMPTY, { x: 4, y: 0 })).v).toBeGreaterThan(0);
    expect(at.log).toEqual(['go']);
    const out = bug({ turnTolerance: 0.25 });
    expect(twist(out, step(out, pose(0, 0, -0.76), EMPTY, { x: 4, y: 0 })).v).toBe(0);
    expect(out.log).toEqual([]);
  });
  it('drives the straight line at cruise speed, steering in proportion to the heading error', () => {
    const p = bug();
    const a = twist(p, step(p, pose(0, 0, 0), EMPTY, { x: 5 * Math.cos(0.1), y: 5 * Math.sin(0.1) }));
    const b = twist(p, step(p, pose(0, 0, 0), EMPTY, { x: 5 * Math.cos(-0.15), y: 5 * Math.sin(-0.15) }));
    expect(a.v).toBeCloseTo(DEFAULT_BUG.speed, 9);
    expect(b.v).toBeCloseTo(DEFAULT_BUG.speed, 9);
    expect(a.w).toBeGreaterThan(0);
    expect(b.w / a.w).toBeCloseTo(-1.5, 9);
    expect(a.text).toMatch(/\(5\.00 m\)/);
  });
  it('slows near the goal to a speed it can stop from before reaching it', () => {
    const p = bug({ goalTolerance: 0.01 });
    const d = 0.04;
    const { v } = twist(p, step(p, pose(0, 0, 0), EMPTY, { x: d, y: 0 }));
    const stop = Math.sqrt(2 * ROBOT.maxWheelAccel * d); // from this speed it stops in d
    expect(v).toBeLessThanOrEqual(stop);
    expect(v).toBeGreaterThan(0.5 * stop);
  });
  it('aims again once the heading error passes 45°, not at 45°', () => {
    const p = bug();
    const goal = { x: 1, y: 1 }; // bearing exactly π/4
    step(p, pose(0, 0, Math.PI / 4), EMPTY, goal);
    expect(twist(p, step(p, pose(0, 0, 0), EMPTY, goal)).v).toBeGreaterThan(0);
    expect(twist(p, step(p, pose(0, 0, -0.01), EMPTY, goal)).v).toBe(0);
    expect(p.log).toEqual(['go', 'aim']);
    expect(twist(p, step(p, pose(0, 0, -0.01), EMPTY, goal)).w).toBe(DEFAULT_BUG.turnRate);
  });
  it('reset goes back to aiming', () => {
    const p = bug();
    step(p, pose(0, 0, 0), EMPTY, { x: 3, y: 0 });
    p.reset();
    expect(last(p)).toBe('aim');
    expect(twist(p, step(p, pose(0, 0, Math.PI / 2), EMPTY, { x: 3, y: 0 })).w).toBeLessThan(0);
  });
});

describe('BugPlanner: what counts as blocked', () => {
  const far = { x: 5, y: 0 };
  it('an obstacle ahead closer than the minimum distance blocks; at the minimum it does not', () => {
    const at = bug({ minFrontDistance: 0.5 });
    expect(twist(at, step(at, pose(0, 0, 0), beams({ 0: 0.5 }), far)).v).toBeGreaterThan(0);
    block(bug(), pose(0, 0, 0), lds(wall(0.4, 0)), far);
  });
  it('a goal nearer than the obstacle ahead needs no avoidance (equal distances: still none)', () => {
    const p = bug();
    expect(twist(p, step(p, pose(0, 0, 0), beams({ 0: 0.25 }), { x: 0.25, y: 0 })).v).toBeGreaterThan(0);
    expect(p.log).toEqual(['go']);
  });
  it('the corridor ahead is the body radius plus the margin wide on each side', () => {
    // A return 0.33 m away at 27°: 0.15 m to the side, inside 0.15 + 0.05 but outside 0.15 − 0.05.
    block(bug(), pose(0, 0, 0), beams({ 27: 0.33 }), far);
    const p = bug();
    expect(twist(p, step(p, pose(0, 0, 0), beams({ 50: 0.33 }), far)).v).toBeGreaterThan(0);
  });
});

describe('BugPlanner: turning parallel to the obstacle', () => {
  it('nearest point of the wall at +30°: the smaller turn, −60°, leaves it on the left', () => {
    const p = bug();
    const theta = 0.5;
    const goal = { x: 5 * Math.cos(theta), y: 5 * Math.sin(theta) };
    block(p, pose(0, 0, theta), lds(wall(0.4, 30 * DEG)), goal);
    expect(twist(p, step(p, pose(0, 0, theta), EMPTY, goal)).w).toBe(-DEFAULT_BUG.turnRate);
    expectTurnTo(p, theta - 60 * DEG, goal);
  });
  it('nearest point at −30° (330° of the scan): it turns +60°', () => {
    const p = bug();
    block(p, pose(0, 0, 0), lds(wall(0.4, -30 * DEG)), { x: 5, y: 0 });
    expectTurnTo(p, 60 * DEG, { x: 5, y: 0 });
  });
  it('a wall square ahead: it turns towards the goal side, across ±π if need be', () => {
    const left = bug();
    block(left, pose(0, 0, 0), lds(wall(0.4, 0)), { x: 5, y: 0.3 });
    expectTurnTo(left, 90 * DEG, { x: 5, y: 0.3 });
    const right = bug();
    block(right, pose(0, 0, 0), lds(wall(0.4, 0)), { x: 5, y: -0.3 });
    expectTurnTo(right, -90 * DEG, { x: 5, y: -0.3 });
    const back = bug();
    const g = { x: 5 * Math.cos(3.05), y: 5 * Math.sin(3.05) };
    block(back, pose(0, 0, 3), lds(wall(0.4, 0)), g);
    expect(twist(back, step(back, pose(0, 0, 3), EMPTY, g)).w).toBe(DEFAULT_BUG.turnRate);
    expectTurnTo(back, 3 + 90 * DEG - 2 * Math.PI, g);
  });
  it('goal straight ahead of a square wall: both turns head as far from it, the tie goes to +90°', () => {
    const p = bug();
    block(p, pose(0, 0, 0), lds(wall(0.4, 0)), { x: 5, y: 0 });
    // Still facing the goal: it keeps turning rather than starting for the goal again.
    const t = twist(p, step(p, pose(0, 0, 0), EMPTY, { x: 5, y: 0 }));
    expect([t.v, t.w]).toEqual([0, DEFAULT_BUG.turnRate]);
    expectTurnTo(p, 90 * DEG, { x: 5, y: 0 });
  });
  it('a turn ends within its tolerance, the bound included', () => {
    const p = bug({ turnTolerance: 0.5 });
    block(p, pose(0, 0, 0), lds(wall(0.4, 0)), { x: 5, y: 0.3 });
    step(p, pose(0, 0, Math.PI / 2 - 0.5 - 1e-9), EMPTY, { x: 5, y: 0.3 });
    expect(last(p)).toBe('turn');
    step(p, pose(0, 0, Math.PI / 2 - 0.5), EMPTY, { x: 5, y: 0.3 }); // exactly 0.5 rad short
    expect(last(p)).toBe('follow');
  });
  it('turns within 0.05 rad of each other count as a tie (goal side wins); beyond, the smaller wins', () => {
    const goal = { x: 5, y: 0.3 };
    const near = bug(); // nearest at +1°: +91° or −89°, 2° apart
    block(near, pose(0, 0, 0), lds(wall(0.4, 1 * DEG)), goal);
    expectTurnTo(near, 91 * DEG, goal);
    const clear = bug(); // nearest at +3°: +93° or −87°, 6° apart
    block(clear, pose(0, 0, 0), lds(wall(0.4, 3 * DEG)), goal);
    expectTurnTo(clear, -87 * DEG, goal);
  });
  it('in a corner it never turns into the side wall, even towards the goal', () => {
    const goal = { x: 5, y: 0.3 };
    // The left wall (0.35 m) is nearer than the one ahead, but outside the front sector.
    const left = bug();
    block(left, pose(0, 0, 0), lds(walls(wall(0.4, 0), wall(0.35, 90 * DEG))), goal);
    expectTurnTo(left, -90 * DEG, goal);
    const right = bug();
    block(right, pose(0, 0, 0), lds(walls(wall(0.4, 0), wall(0.35, -90 * DEG))), { x: 5, y: -0.3 });
    expectTurnTo(right, 90 * DEG, { x: 5, y: -0.3 });
  });
  it('a way out counts as open only beyond the minimum distance and clear of the whole body', () => {
    const goal = { x: 5, y: 0.3 };
    // Exact beams at −π/2, 0, π/2: a wall 0.25 m ahead, a return exactly minFrontDistance (0.5) to the left.
    const exact = scan(3, -Math.PI / 2, Math.PI / 2, (_, i) => [NaN, 0.25, 0.5][i]!);
    const p = bug({ minFrontDistance: 0.5 });
    block(p, pose(0, 0, 0), exact, goal);
    expectTurnTo(p, -90 * DEG, goal);
    // The mirror: exactly 0.5 to the right, the goal to the right; it turns left.
    const mirror = scan(3, -Math.PI / 2, Math.PI / 2, (_, i) => [0.5, 0.25, NaN][i]!);
    const m = bug({ minFrontDistance: 0.5 });
    block(m, pose(0, 0, 0), mirror, { x: 5, y: -0.3 });
    expectTurnTo(m, 90 * DEG, { x: 5, y: -0.3 });
    // A return 0.33 m away at 117°: 0.29 m along +90°, 0.15 m to its side (inside 0.2, outside 0.1).
    const q = bug();
    block(q, pose(0, 0, 0), lds(walls(wall(0.4, 0), (a) => (Math.abs(a - 117 * DEG) < 1e-9 ? 0.33 : NaN))), goal);
    expectTurnTo(q, -90 * DEG, goal);
  });
});

/** A fresh planner at the origin facing +x, a wall square ahead, the goal a little to side `sign`: turned and following. */
function intoFollow(sign: 1 | -1, o: Partial<BugOptions> = {}): { p: BugPlanner; goal: Point2; heading: number } {
  const p = bug(o);
  const goal = { x: 5, y: 0.3 * sign };
  block(p, pose(0, 0, 0), lds(wall(0.4, 0)), goal);
  const heading = sign * 90 * DEG;
  const t = twist(p, step(p, pose(0, 0, heading), EMPTY, goal));
  expect([t.v, t.w, last(p)]).toEqual([0, 0, 'follow']);
  expect(t.text).toMatch(/obstacle/);
  return { p, goal, heading };
}

/** The wall it follows, on side `side` (1 left, −1 right) at distance d, as the robot sees it. */
const alongside = (side: 1 | -1, d: number): Scan => lds(wall(d, side * 90 * DEG));

describe('BugPlanner: following, leaving, and back to the goal', () => {
  it.each([1, -1] as const)('goal on side %i: turn away, follow the wall, run past its end, turn round it, run, aim', (sign) => {
    const { p, goal, heading } = intoFollow(sign, { safetyRun: 0.5 });
    const side = (-sign) as 1 | -1; // turned towards the goal: the wall is on the other side
    const x0 = -1; // an origin off (0, 0), so a run is measured from where it started
    const f = twist(p, step(p, pose(x0, 2, heading), alongside(side, 0.4), goal));
    expect([f.v, last(p)]).toEqual([DEFAULT_BUG.speed, 'follow']);
    expect(f.text).toMatch(/side 0\.40 m/);
    const y = (d: number): number => 2 + sign * d;
    const open = twist(p, step(p, pose(x0, y(0.25), heading), EMPTY, goal)); // the wall ended
    expect([open.v, last(p)]).toEqual([DEFAULT_BUG.speed, 'leave-run']);
    expect(open.text).toMatch(/clear/);
    const run1 = twist(p, step(p, pose(x0, y(0.5), heading), EMPTY, goal));
    expect([run1.v, last(p)]).toEqual([DEFAULT_BUG.speed, 'leave-run']);
    expect(run1.text).toMatch(/1\/2/);
    step(p, pose(x0, y(0.75), heading), EMPTY, goal); // 0.5 m run: turn 90° towards the wall's side
    expect(last(p)).toBe('leave-turn');
    const turn = twist(p, step(p, pose(x0, y(0.75), heading), EMPTY, goal));
    expect([turn.v, turn.w]).toEqual([0, side * DEFAULT_BUG.turnRate]);
    expect(turn.text).toMatch(/90°/);
    step(p, pose(x0, y(0.75), heading + side * 88 * DEG), EMPTY, goal);
    expect(last(p)).toBe('leave-run');
    const run2 = twist(p, step(p, pose(x0 + 0.25, y(0.75), 0), EMPTY, goal));
    expect([run2.v, last(p)]).toEqual([DEFAULT_BUG.speed, 'leave-run']);
    expect(run2.text).toMatch(/2\/2/);
    step(p, pose(x0 + 0.5, y(0.75), 0), EMPTY, goal);
    expect(p.log).toEqual(['go', 'turn', 'follow', 'leave-run', 'leave-turn', 'leave-run', 'aim']);
  });
  it('follows while the wall is no farther than the side threshold, watching its own side only', () => {
    const { p, goal, heading } = intoFollow(1);
    step(p, pose(0, 0, heading), alongside(-1, DEFAULT_BUG.sideThreshold), goal);
    expect(last(p)).toBe('follow');
    step(p, pose(0, 0, heading), alongside(1, 0.4), goal); // a wall on the other side does not count
    expect(last(p)).toBe('leave-run');
  });
  it('steers back to its heading in proportion to the error while following and running', () => {
    const { p, goal, heading } = intoFollow(1);
    const a = twist(p, step(p, pose(0, 0, heading - 0.02), alongside(-1, 0.4), goal));
    const b = twist(p, step(p, pose(0, 0, heading + 0.04), alongside(-1, 0.4), goal));
    expect(a.w).toBeGreaterThan(0);
    expect(b.w / a.w).toBeCloseTo(-2, 6);
    step(p, pose(0, 0, heading), EMPTY, goal);
    const c = twist(p, step(p, pose(0, 0.1, heading - 0.02), EMPTY, goal));
    const d = twist(p, step(p, pose(0, 0.2, heading + 0.04), EMPTY, goal));
    expect(last(p)).toBe('leave-run');
    expect(c.w).toBeGreaterThan(0);
    expect(d.w / c.w).toBeCloseTo(-2, 6);
  });
  it('blocked while following or while leaving: it turns parallel again', () => {
    const f = intoFollow(1);
    const ahead = lds(walls(wall(0.4, 0), wall(0.4, -90 * DEG)));
    const t = twist(f.p, step(f.p, pose(0, 0, f.heading), ahead, f.goal));
    expect([t.v, t.w, last(f.p)]).toEqual([0, 0, 'turn']);
    expect(t.text).toMatch(/blocked/);
    const l = intoFollow(1);
    step(l.p, pose(0, 0, l.heading), EMPTY, l.goal);
    const u = twist(l.p, step(l.p, pose(0, 0.1, l.heading), lds(wall(0.4, 0)), l.goal));
    expect([u.v, u.w, last(l.p)]).toEqual([0, 0, 'turn']);
    expect(u.text).toMatch(/blocked/);
  });
});
