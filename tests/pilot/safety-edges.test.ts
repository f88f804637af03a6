/**
 * Edge cases of the safety layer (src/pilot/safety.ts), each value worked out by hand from
 * the geometry of a disc of radius r whose centre drives a straight line or a circle:
 * returns exactly at the radius, exactly ahead, behind, abeam; the stopping-distance formula
 * v·T + v²/(2a) = free at points where it comes out exact; standing and turning robots; which
 * way it turns away; scans with NaN/Infinity; what the recent-obstacles memory keeps.
 */
import { describe, expect, it } from 'vitest';
import { DEFAULT_ROBOT, type RobotParams } from '../../src/core/params.js';
import { twistToWheels, wheelsToTwist } from '../../src/core/drive.js';
import type { DriveCommand, Scan } from '../../src/core/types.js';
import { applySafety, DEFAULT_SAFETY, freeTravel, RecentObstacles, type SafetyOptions } from '../../src/pilot/safety.js';

const DEG = Math.PI / 180;
/** Body plus margin with the defaults: 0.15 + 0.03 m. */
const R_SAFE = DEFAULT_ROBOT.bodyRadius + DEFAULT_SAFETY.margin;

/** A 360-beam, 1° scan starting at `angleMin`, every beam NaN except `beams` (index → range). */
function scan(angleMin: number, beams: Record<number, number> = {}): Scan {
  const ranges = new Float32Array(360).fill(NaN);
  for (const [i, d] of Object.entries(beams)) ranges[Number(i)] = d;
  return { stamp: 0, angleMin, angleIncrement: DEG, rangeMin: 0.15, rangeMax: 6, ranges };
}

const empty = (): Scan => scan(0);

function twist(cmd: DriveCommand, robot: RobotParams = DEFAULT_ROBOT): { v: number; w: number } {
  return wheelsToTwist(cmd, robot.wheelBase);
}

/**
 * A robot whose numbers make the stopping formula exact in binary: r = 0.25 m (no margin),
 * a = 0.5 m/s², T = 0.5 s, wheels up to 1 m/s (nothing is clipped by the wheel limit).
 */
const EXACT_ROBOT: RobotParams = { ...DEFAULT_ROBOT, bodyRadius: 0.25, maxWheelSpeed: 1, maxWheelAccel: 0.5 };
const EXACT_OPTS: SafetyOptions = { ...DEFAULT_SAFETY, margin: 0, latency: 0.5 };

describe('freeTravel on a straight line', () => {
  it('a return exactly ahead is reached after its distance minus the radius; one behind never, and the other way round in reverse', () => {
    expect(freeTravel([0.5, 0], R_SAFE, 0.2)).toBeCloseTo(0.5 - 0.18, 12);
    expect(freeTravel([0.5, 0], R_SAFE, -0.2)).toBe(Infinity);
    expect(freeTravel([-0.5, 0], R_SAFE, 0.2)).toBe(Infinity);
    expect(freeTravel([-0.5, 0], R_SAFE, -0.2)).toBeCloseTo(0.5 - 0.18, 12);
    // 0.1 m off the centre line: the disc's front meets it sqrt(r² − 0.1²) = 0.14967 m before its x.
    expect(freeTravel([0.5, 0.1], R_SAFE, 0.2)).toBeCloseTo(0.5 - Math.sqrt(0.0324 - 0.01), 12);
    expect(freeTravel([-0.5, -0.1], R_SAFE, -0.2)).toBeCloseTo(0.5 - Math.sqrt(0.0324 - 0.01), 12);
  });

  it('a return exactly at the radius to the side is grazed, not hit; a millimetre inside it is hit', () => {
    for (const y of [R_SAFE, -R_SAFE]) {
      expect(freeTravel([0.5, y], R_SAFE, 0.2), `y=${y}`).toBe(Infinity);
      expect(freeTravel([-0.5, y], R_SAFE, -0.2), `y=${y}`).toBe(Infinity);
    }
    // 1 mm inside the corridor: contact sqrt(0.18² − 0.179²) = 0.018947 m before its x.
    expect(freeTravel([0.5, 0.179], R_SAFE, 0.2)).toBeCloseTo(0.5 - Math.sqrt(0.18 ** 2 - 0.179 ** 2), 9);
  });

  it('a return exactly abeam inside the margin does not stop it: driving on moves the disc away from it', () => {
    // Centre at (s, 0), point at (0, ±0.1): the distance sqrt(s² + 0.01) only grows.
    for (const y of [0.1, -0.1]) {
      expect(freeTravel([0, y], R_SAFE, 0.2), `y=${y}`).toBe(Infinity);
      expect(freeTravel([0, y], R_SAFE, -0.2), `y=${y}`).toBe(Infinity);
    }
    // The same distance but ahead of the centre: already touching it and moving in.
    expect(freeTravel([0.05, 0.1], R_SAFE, 0.2)).toBe(0);
  });

  it('a standing robot (v = 0) looks forward: what is ahead counts, what is behind does not', () => {
    expect(freeTravel([0.5, 0], R_SAFE, 0)).toBeCloseTo(0.32, 12);
    expect(freeTravel([-0.5, 0], R_SAFE, 0)).toBe(Infinity);
  });

  it('the nearest of several returns decides, in any order; no returns is free', () => {
    // 0.6 − 0.18 = 0.42, 0.4 − 0.18 = 0.22, and one behind.
    expect(freeTravel([0.6, 0, 0.4, 0, -0.3, 0], R_SAFE, 0.2)).toBeCloseTo(0.22, 12);
    expect(freeTravel([-0.3, 0, 0.4, 0, 0.6, 0], R_SAFE, 0.2)).toBeCloseTo(0.22, 12);
    expect(freeTravel([], R_SAFE, 0.2)).toBe(Infinity);
  });
});

describe('freeTravel on an arc', () => {
  // A unit circle (|w/v| = 1): a return on the path at angle φ = 0.25 rad round the centre
  // is at chord distance r = 0.18 from the centre's position at angle φ − 2·asin(r/2R), so
  // the free arc length is R·(φ − 2·asin(0.09)) = 0.25 − 0.180244 = 0.069756 m.
  const phi = 0.25;
  const onPath = { x: Math.sin(phi), y: 1 - Math.cos(phi) };
  const expected = phi - 2 * Math.asin(0.09);

  it('a return on the path is reached at the same arc length turning left or right, forward or in reverse', () => {
    // Forward left turns to +y; forward right to −y; reverse with w > 0 goes to (−x, −y), with w < 0 to (−x, +y).
    expect(freeTravel([onPath.x, onPath.y], R_SAFE, 0.25, 0.25)).toBeCloseTo(expected, 9);
    expect(freeTravel([onPath.x, -onPath.y], R_SAFE, 0.25, -0.25)).toBeCloseTo(expected, 9);
    expect(freeTravel([-onPath.x, -onPath.y], R_SAFE, -0.25, 0.25)).toBeCloseTo(expected, 9);
    expect(freeTravel([-onPath.x, onPath.y], R_SAFE, -0.25, -0.25)).toBeCloseTo(expected, 9);
  });

  it('a return exactly at the outer edge of the swept band (R + r from the centre) is grazed, not hit', () => {
    // R = 1, r = 0.25: (0.75, 0) is 1.25 from the left turn's centre (0, 1) (a 3-4-5 triangle), and from the right turn's (0, −1).
    expect(freeTravel([0.75, 0], 0.25, 1, 1)).toBe(Infinity);
    expect(freeTravel([0.75, 0], 0.25, 1, -1)).toBe(Infinity);
    expect(freeTravel([-0.75, 0], 0.25, -1, 1)).toBe(Infinity);
    // 1 cm nearer the centre it is in the band: hit before the centre reaches its bearing atan2(0.74, 1) round the circle.
    const t = freeTravel([0.74, 0], 0.25, 1, 1);
    expect(t).toBeGreaterThan(0);
    expect(t).toBeLessThan(Math.atan2(0.74, 1));
  });

  it('a return already inside the disc stops it when ahead of the centre, and not when behind or abeam', () => {
    // Ahead (px > 0) on a unit left turn: touching and moving in.
    expect(freeTravel([0.1, 0], R_SAFE, 0.2, 0.2)).toBe(0);
    expect(freeTravel([0.1, 0.05], R_SAFE, 0.2, -0.2)).toBe(0);
    // Exactly on the disc's edge, straight ahead: touching now.
    expect(freeTravel([0.25, 0], 0.25, 1, 1)).toBe(0);
    // Behind or abeam: the disc moves off it and comes back only after most of a lap of 2π m
    // (for (0, 0.1): |centre − point|² = 1.81 − 1.8·cos θ is back to r² at θ = 2π − 0.158).
    expect(freeTravel([-0.1, 0], R_SAFE, 0.2, 0.2)).toBeGreaterThan(2 * Math.PI - 0.5);
    expect(freeTravel([0, 0.1], R_SAFE, 0.2, 0.2)).toBeGreaterThan(2 * Math.PI - 0.5);
    expect(freeTravel([0, -0.1], R_SAFE, 0.2, -0.2)).toBeGreaterThan(2 * Math.PI - 0.5);
  });

  it('a curvature of 1/1000 m is still an arc: a return 5 m to the left 100 m on is hit', () => {
    // Centre (0, 1000); the point (100, 5) is d = sqrt(100² + 995²) = 1000.0125 from it, 1.25 cm outside
    // the path, which reaches its bearing after 1000·atan(100/995) = 100.1664 m; the disc touches
    // sqrt(0.18² − 0.0125²) = 0.1796 m before that: 99.987 m. A straight line would pass 5 m beside it.
    expect(freeTravel([100, 5], R_SAFE, 1, 0.001)).toBeCloseTo(99.987, 2);
  });

  it('turning on the spot (v = 0) touches nothing outside the disc', () => {
    expect(freeTravel([0.2, 0, 0, -0.2, -0.19, 0.01], R_SAFE, 0, 1)).toBe(Infinity);
    expect(freeTravel([0.2, 0], R_SAFE, 0, -1)).toBe(Infinity);
  });
});

describe('applySafety: the stopping distance', () => {
  it('caps the speed where v·T + v²/(2a) equals the free distance, forward and in reverse (defaults: a = 0.5, T = 0.2)', () => {
    // free = 0.08 m: v = 0.2 gives 0.2·0.2 + 0.04/1 = 0.08.
    const ahead = applySafety(twistToWheels(0.3, 0, DEFAULT_ROBOT), empty(), DEFAULT_ROBOT, DEFAULT_SAFETY, [R_SAFE + 0.08, 0]);
    expect(ahead.action).toBe('slowed');
    expect(ahead.freeDistance).toBeCloseTo(0.08, 12);
    expect(ahead.cmd.left).toBeCloseTo(0.2, 12);
    expect(ahead.cmd.right).toBeCloseTo(0.2, 12);
    const back = applySafety(twistToWheels(-0.3, 0, DEFAULT_ROBOT), empty(), DEFAULT_ROBOT, DEFAULT_SAFETY, [-(R_SAFE + 0.08), 0]);
    expect(back.action).toBe('slowed');
    expect(back.cmd.left).toBeCloseTo(-0.2, 12);
    expect(back.cmd.right).toBeCloseTo(-0.2, 12);
    // free = 0.03 m: v = 0.1 gives 0.02 + 0.01. Below that the command is left alone.
    const slow = twistToWheels(0.09, 0, DEFAULT_ROBOT);
    const left = applySafety(slow, empty(), DEFAULT_ROBOT, DEFAULT_SAFETY, [R_SAFE + 0.03, 0]);
    expect(left.action).toBeUndefined();
    expect(left.cmd).toEqual(slow);
    const capped = applySafety(twistToWheels(0.15, 0, DEFAULT_ROBOT), empty(), DEFAULT_ROBOT, DEFAULT_SAFETY, [R_SAFE + 0.03, 0]);
    expect(twist(capped.cmd).v).toBeCloseTo(0.1, 12);
  });

  it('a return on the far side of the motion does not slow it: behind when forward, ahead when in reverse', () => {
    const fwd = twistToWheels(0.3, 0, DEFAULT_ROBOT);
    expect(applySafety(fwd, empty(), DEFAULT_ROBOT, DEFAULT_SAFETY, [-(R_SAFE + 0.01), 0])).toEqual({ cmd: fwd, freeDistance: Infinity });
    const rev = twistToWheels(-0.3, 0, DEFAULT_ROBOT);
    const scanAhead = scan(0, { 0: 0.2 });
    expect(applySafety(rev, scanAhead, DEFAULT_ROBOT)).toEqual({ cmd: rev, freeDistance: Infinity });
  });

  it('exactly the stopping speed is allowed as is; above it is slowed to it (a = 0.5, T = 0.5, free = 0.5: v = 0.5)', () => {
    // 0.5·0.5 + 0.5²/(2·0.5) = 0.25 + 0.25 = 0.5, all exact in binary. r = 0.25: the return at 0.75 leaves 0.5.
    const atLimit: DriveCommand = { left: 0.5, right: 0.5 };
    const same = applySafety(atLimit, scan(0, { 0: 0.75 }), EXACT_ROBOT, EXACT_OPTS);
    expect(same.action).toBeUndefined();
    expect(same.freeDistance).toBe(0.5);
    expect(same.cmd).toBe(atLimit);
    const over = applySafety({ left: 0.6, right: 0.6 }, scan(0, { 0: 0.75 }), EXACT_ROBOT, EXACT_OPTS);
    expect(over.action).toBe('slowed');
    expect(over.cmd).toEqual({ left: 0.5, right: 0.5 });
    // In reverse towards a return behind (beam 180 at π: cos π = −1 exactly).
    const rev = applySafety({ left: -0.6, right: -0.6 }, scan(0, { 180: 0.75 }), EXACT_ROBOT, EXACT_OPTS);
    expect(rev.action).toBe('slowed');
    expect(rev.cmd.left).toBeCloseTo(-0.5, 12);
    expect(rev.cmd.right).toBeCloseTo(-0.5, 12);
  });

  it('slowing on an arc keeps the arc: left and right, forward and in reverse', () => {
    // The return on the unit circle at φ = 0.25 leaves free = 0.069756 m (see freeTravel on an arc);
    // v·0.2 + v² = 0.069756 gives v = −0.1 + sqrt(0.01 + 0.069756) = 0.182411, and w = ±v (|w/v| = 1).
    const x = Math.sin(0.25);
    const y = 1 - Math.cos(0.25);
    const cases: [v: number, w: number, px: number, py: number][] = [
      [0.25, 0.25, x, y],
      [0.25, -0.25, x, -y],
      [-0.25, 0.25, -x, -y],
      [-0.25, -0.25, -x, y],
    ];
    for (const [v, w, px, py] of cases) {
      const out = applySafety(twistToWheels(v, w, DEFAULT_ROBOT), empty(), DEFAULT_ROBOT, DEFAULT_SAFETY, [px, py]);
      expect(out.action, `v=${v} w=${w}`).toBe('slowed');
      expect(out.freeDistance, `v=${v} w=${w}`).toBeCloseTo(0.069756, 5);
      const t = twist(out.cmd);
      expect(t.v, `v=${v} w=${w}`).toBeCloseTo(Math.sign(v) * 0.182411, 5);
      expect(t.w, `v=${v} w=${w}`).toBeCloseTo(Math.sign(w) * 0.182411, 5);
      // And it can stop in time: v·T + v²/(2a) ≤ free.
      expect(Math.abs(t.v) * 0.2 + t.v * t.v).toBeLessThanOrEqual(out.freeDistance + 1e-12);
    }
  });

  it('a robot allowed no more than 2 cm/s turns away rather than crawl (a = 0.0008, T = 0, free = 0.25: v = 0.02)', () => {
    // v²/(2a) = 0.0004/0.0016 = 0.25 m: exactly the crawl speed, which counts as stopping.
    const robot: RobotParams = { ...EXACT_ROBOT, maxWheelAccel: 2 * 0.02 * 0.02 };
    const opts: SafetyOptions = { ...EXACT_OPTS, latency: 0 };
    const crawl = applySafety({ left: 0.05, right: 0.05 }, scan(0, { 0: 0.5 }), robot, opts);
    expect(crawl.action).toBe('turned-away');
    expect(crawl.freeDistance).toBe(0.25);
    // With free = 1 m it may do sqrt(2·0.0008·1) = 0.04 m/s: slowed to that.
    const slowed = applySafety({ left: 0.05, right: 0.05 }, scan(0, { 0: 1.25 }), robot, opts);
    expect(slowed.action).toBe('slowed');
    expect(twist(slowed.cmd, robot).v).toBeCloseTo(0.04, 12);
  });

  it('a standing or spinning robot is left alone however close things are; the slightest creep into a touching return is not', () => {
    const touching = scan(0, { 0: 0.16, 90: 0.16, 180: 0.16, 270: 0.16 });
    const stand: DriveCommand = { left: 0, right: 0 };
    expect(applySafety(stand, touching, DEFAULT_ROBOT)).toEqual({ cmd: stand, freeDistance: Infinity });
    const spin: DriveCommand = { left: -0.1, right: 0.1 };
    expect(applySafety(spin, touching, DEFAULT_ROBOT)).toEqual({ cmd: spin, freeDistance: Infinity });
    // v = 1 µm/s forward into a return 0.16 m ahead, inside the 0.18 m disc: free 0, it must turn away.
    const creep = applySafety({ left: 1e-6, right: 1e-6 }, scan(0, { 0: 0.16 }), DEFAULT_ROBOT);
    expect(creep.action).toBe('turned-away');
    expect(creep.freeDistance).toBe(0);
  });
});

describe('applySafety: stopping, and which way it turns away', () => {
  it('stopped with a turn of its own, it keeps turning at the commanded rate on the spot', () => {
    // v = 0.1, w = 0.5 (R = 0.2) with a return inside the disc just ahead: free 0.
    const out = applySafety(twistToWheels(0.1, 0.5, DEFAULT_ROBOT), empty(), DEFAULT_ROBOT, DEFAULT_SAFETY, [0.1, 0]);
    expect(out.action).toBe('stopped');
    expect(out.freeDistance).toBe(0);
    // w·L/2 = 0.5·0.1 = 0.05 on each wheel, opposite ways.
    expect(out.cmd.left).toBeCloseTo(-0.05, 12);
    expect(out.cmd.right).toBeCloseTo(0.05, 12);
  });

  it('a turn of exactly 0.05 rad/s is not a turn of its own: it turns away instead; 0.06 rad/s is kept', () => {
    // Wheel base 1 m: w = right − left = 0.1 − 0.05 = 0.05 exactly (0.1 is 2·0.05 in binary).
    const robot: RobotParams = { ...DEFAULT_ROBOT, wheelBase: 1 };
    const barely = applySafety({ left: 0.05, right: 0.1 }, empty(), robot, DEFAULT_SAFETY, [0.1, 0]);
    expect(barely.action).toBe('turned-away');
    const turning = applySafety({ left: 0.05, right: 0.11 }, empty(), robot, DEFAULT_SAFETY, [0.1, 0]);
    expect(turning.action).toBe('stopped');
  });

  // Scans from −π (beam i at −180° + i°): 150 is 30° right, 210 is 30° left, 180 dead ahead.
  // Returns at 0.17 and 0.175 m 30° off the heading are inside the 0.18 m disc ahead of the centre: free 0.
  const go = twistToWheels(0.2, 0, DEFAULT_ROBOT);
  const junk = { 10: Infinity, 100: NaN, 300: Infinity, 359: NaN };

  it('turns away from the nearest return: right when it is on the left, at the turn-away rate', () => {
    const out = applySafety(go, scan(-Math.PI, { ...junk, 150: 0.175, 210: 0.17 }), DEFAULT_ROBOT);
    expect(out.action).toBe('turned-away');
    expect(out.freeDistance).toBe(0);
    // w = −0.8 rad/s on the spot: wheels ∓0.8·0.1.
    expect(out.cmd.left).toBeCloseTo(0.08, 12);
    expect(out.cmd.right).toBeCloseTo(-0.08, 12);
  });

  it('turns away from the nearest return: left when it is on the right, whatever non-finite ranges the scan holds', () => {
    const out = applySafety(go, scan(-Math.PI, { ...junk, 150: 0.17, 210: 0.175 }), DEFAULT_ROBOT);
    expect(out.action).toBe('turned-away');
    expect(out.cmd.left).toBeCloseTo(-0.08, 12);
    expect(out.cmd.right).toBeCloseTo(0.08, 12);
  });

  it('turns away from a return on the right also in a scan that runs from 0 to 2π (the simulator\'s)', () => {
    // Beam 330 of a scan from 0: 30° right of the heading, 0.17 m away, inside the disc: turn left.
    const out = applySafety(go, scan(0, { ...junk, 330: 0.17 }), DEFAULT_ROBOT);
    expect(out.action).toBe('turned-away');
    expect(twist(out.cmd).w).toBeCloseTo(0.8, 12);
  });

  it('two returns at the same range: the first beam of the scan decides (here the one on the right: turn left)', () => {
    const out = applySafety(go, scan(-Math.PI, { ...junk, 150: 0.17, 210: 0.17 }), DEFAULT_ROBOT);
    expect(twist(out.cmd).w).toBeCloseTo(0.8, 12);
  });

  it('a return dead ahead (bearing 0) makes it turn right; a stop from memory alone, with an empty scan, turns left', () => {
    const ahead = applySafety(go, scan(0, { ...junk, 0: 0.17 }), DEFAULT_ROBOT);
    expect(ahead.action).toBe('turned-away');
    expect(twist(ahead.cmd).w).toBeCloseTo(-0.8, 12);
    const remembered = applySafety(go, empty(), DEFAULT_ROBOT, DEFAULT_SAFETY, [0.17, 0]);
    expect(remembered.action).toBe('turned-away');
    expect(twist(remembered.cmd).w).toBeCloseTo(0.8, 12);
  });

  it('reversing into a return behind it turns away too; the turn-away rate is the option given', () => {
    // Beam 160 of a scan from 0: 20° left of straight back, at 0.17 m: behind the centre, inside the 0.18 m disc.
    const opts = { ...DEFAULT_SAFETY, turnAwayRate: 0.5 };
    const out = applySafety(twistToWheels(-0.2, 0, DEFAULT_ROBOT), scan(0, { 160: 0.17 }), DEFAULT_ROBOT, opts);
    expect(out.action).toBe('turned-away');
    expect(out.freeDistance).toBe(0);
    // The return is at bearing 160° (on the left): turn right at 0.5 rad/s.
    expect(twist(out.cmd).w).toBeCloseTo(-0.5, 12);
  });

  it('a scan of nothing but NaN and Infinity is free; one real return among them is measured', () => {
    const blank = scan(0, Object.fromEntries(Array.from({ length: 360 }, (_, i) => [i, i % 2 ? Infinity : NaN])));
    expect(applySafety(go, blank, DEFAULT_ROBOT)).toEqual({ cmd: go, freeDistance: Infinity });
    blank.ranges[0] = 0.5;
    expect(applySafety(go, blank, DEFAULT_ROBOT).freeDistance).toBeCloseTo(0.5 - R_SAFE, 12);
  });
});

describe('RecentObstacles', () => {
  const limits = { distance: 0.2, angle: 0.5 };
  const origin = { x: 0, y: 0, theta: 0 };

  it('carries a remembered return by the motion: driving forward, and turning on the spot', () => {
    const m = new RecentObstacles(3, limits, 0.15);
    m.update(scan(0, { 0: 1, 90: 0.5 }), origin);
    // 0.1 m forward: (1, 0) → (0.9, 0) and (0, 0.5) → (−0.1, 0.5).
    const moved = m.update(empty(), { x: 0.1, y: 0, theta: 0 });
    expect(moved.length).toBe(4);
    expect(moved[0]).toBeCloseTo(0.9, 9);
    expect(moved[1]).toBeCloseTo(0, 9);
    expect(moved[2]).toBeCloseTo(-0.1, 9);
    expect(moved[3]).toBeCloseTo(0.5, 9);

    const t = new RecentObstacles(3, limits, 0.15);
    t.update(scan(0, { 0: 1 }), origin);
    // Turned 0.3 rad left: the return now lies 0.3 rad to the right.
    const turned = t.update(empty(), { x: 0, y: 0, theta: 0.3 });
    expect(turned[0]).toBeCloseTo(Math.cos(0.3), 9);
    expect(turned[1]).toBeCloseTo(-Math.sin(0.3), 9);
  });

  it('a step exactly at the believable limits keeps the memory; beyond them forgets it', () => {
    const far = new RecentObstacles(3, limits, 0.15);
    far.update(scan(0, { 0: 1 }), origin);
    const kept = far.update(empty(), { x: 0.2, y: 0, theta: 0 });
    expect(kept.length).toBe(2);
    expect(kept[0]).toBeCloseTo(0.8, 12);
    expect(kept[1]).toBeCloseTo(0, 12);
    far.clear();
    far.update(scan(0, { 0: 1 }), origin);
    expect(far.update(empty(), { x: 0.2001, y: 0, theta: 0 }).length).toBe(0);

    const turn = new RecentObstacles(3, limits, 0.15);
    turn.update(scan(0, { 0: 1 }), origin);
    const rotated = turn.update(empty(), { x: 0, y: 0, theta: 0.5 });
    expect(rotated.length).toBe(2);
    expect(rotated[0]).toBeCloseTo(Math.cos(0.5), 9);
    expect(rotated[1]).toBeCloseTo(-Math.sin(0.5), 9);
    turn.clear();
    turn.update(scan(0, { 0: 1 }), origin);
    expect(turn.update(empty(), { x: 0, y: 0, theta: -0.5001 }).length).toBe(0);
  });

  it('keeps a return exactly on the body edge and beside it, drops one inside the body', () => {
    const m = new RecentObstacles(3, limits, 0.25);
    // 0.25 ahead (on the edge), 0.5 to the left, 0.2 to the right (inside: cannot be there).
    m.update(scan(0, { 0: 0.25, 90: 0.5, 270: 0.2 }), origin);
    const out = m.update(empty(), origin);
    expect(out.length).toBe(4);
    expect(out[0]).toBe(0.25);
    expect(out[1]).toBe(0);
    expect(out[2]).toBeCloseTo(0, 9);
    expect(out[3]).toBeCloseTo(0.5, 9);
  });

  it('remembers nothing with a window of 0 scans, skips NaN and Infinity, and forgets on clear()', () => {
    const none = new RecentObstacles(0, limits, 0.15);
    none.update(scan(0, { 0: 1 }), origin);
    expect(none.update(scan(0, { 0: 1 }), origin).length).toBe(0);

    const m = new RecentObstacles(3, limits, 0.15);
    m.update(scan(0, { 0: 1, 1: NaN, 2: Infinity }), origin);
    expect(m.update(empty(), origin).length).toBe(2);
    m.clear();
    expect(m.update(empty(), origin).length).toBe(0);
  });
});

describe('freeTravel on a tight arc, with a return already inside the disc behind the centre', () => {
  /** Travel until the disc, having left (px, py), touches it again: the centre swept along the left arc of radius R in 0.1 mm steps. */
  function reentry(px: number, py: number, r: number, R: number): number {
    let left = false;
    for (let s = 0; s < 2 * Math.PI * R + 0.01; s += 1e-4) {
      const cx = R * Math.sin(s / R), cy = R - R * Math.cos(s / R);
      const inside = Math.hypot(px - cx, py - cy) <= r;
      if (!inside) left = true;
      else if (left) return s;
    }
    return Infinity;
  }

  it('is the travel until the turning disc swings back into it, not "never"', () => {
    // v 0.05 m/s, w 0.5 rad/s: a left turn of radius 0.1 m round (0, 0.1); the disc is 0.18 m.
    const expected = reentry(-0.05, 0.17, 0.18, 0.1);
    expect(expected).toBeLessThan(0.2);
    expect(freeTravel([-0.05, 0.17], 0.18, 0.05, 0.5)).toBeCloseTo(expected, 3);
    // Other points inside the disc and behind, on left turns of 0.1–0.4 m (right ones are mirrored): as the sweep finds.
    for (const [px, py, R] of [[-0.1, 0.1, 0.2], [-0.02, -0.15, 0.1], [-0.12, 0.05, 0.4], [-0.17, 0, 0.15]] as const) {
      const w = 0.05 / R;
      const t = freeTravel([px, py], 0.18, 0.05, w);
      expect(t).toBeCloseTo(reentry(px, py, 0.18, R), 3);
    }
  });

  it('a return behind that the disc never leaves (nearly turning in place) is no reason to brake', () => {
    // v 0.01 m/s, w 0.5 rad/s: radius 0.02 m; (−0.1, 0) is 0.102 m from the turn centre, within
    // 0.18 m of every point of the centre's circle: the sweep never leaves it.
    expect(reentry(-0.1, 0, 0.18, 0.02)).toBe(Infinity);
    expect(freeTravel([-0.1, 0], 0.18, 0.01, 0.5)).toBe(Infinity);
  });
});
