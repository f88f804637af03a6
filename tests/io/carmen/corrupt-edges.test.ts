import { describe, expect, it } from 'vitest';
import { corruptIncrement, OdometryCorrupter, type CorruptOptions, type LaserReportFilter } from '../../../src/io/carmen/corrupt.js';
import { Rng } from '../../../src/core/rng.js';
import { wrapAngle } from '../../../src/core/angle.js';
import { between, compose, inverse, type Pose2 } from '../../../src/core/pose.js';
import type { CarmenRecord } from '../../../src/io/carmen/types.js';

type Laser = Extract<CarmenRecord, { type: 'FLASER' | 'RLASER' }>;
type RobotLaser = Extract<CarmenRecord, { type: 'ROBOTLASER1' }>;
type Odom = Extract<CarmenRecord, { type: 'ODOM' }>;

const NONE: CorruptOptions = { trans: 0, rot: 0, biasRadius: 0, biasBase: 0 };

function laser(p: Pose2, stamp: number, type: 'FLASER' | 'RLASER' = 'FLASER'): Laser {
  return { type, ranges: new Float32Array([1, 2, 3]), laserPose: p, odomPose: { ...p }, stamp, host: 'h', loggerStamp: stamp + 0.01 };
}
function odom(p: Pose2, stamp: number): Odom {
  return { type: 'ODOM', pose: p, tv: 0.5, rv: 0.1, accel: 0, stamp, host: 'h', loggerStamp: stamp };
}
function robotLaser(p: Pose2, robot: Pose2, stamp: number): RobotLaser {
  return {
    type: 'ROBOTLASER1', laserType: 0, startAngle: -1.5, fov: 3, angularResolution: 1, maxRange: 50, accuracy: 0.01, remissionMode: 0,
    ranges: new Float32Array([4, 5, 6, 7]), remissions: new Float32Array(0), laserPose: p, robotPose: robot,
    tv: 0, rv: 0, forwardSafetyDist: 0, sideSafetyDist: 0, turnAxis: 0, stamp, host: 'h', loggerStamp: stamp,
  };
}

/** A curving drive: 0.3 m steps turning 0.15 rad each, so drift has x, y and heading parts. */
function arc(n: number): Pose2[] {
  const out: Pose2[] = [];
  let x = 0, y = 0, th = 0.2;
  for (let i = 0; i < n; i++) {
    out.push({ x, y, theta: wrapAngle(th) });
    x += 0.3 * Math.cos(th);
    y += 0.3 * Math.sin(th);
    th += 0.15;
  }
  return out;
}

function feed(c: OdometryCorrupter, recs: CarmenRecord[]): CarmenRecord[] {
  return [...recs.flatMap((r) => c.push(r)), ...c.finish()];
}

const ofType = <T extends CarmenRecord['type']>(recs: CarmenRecord[], t: T) => recs.filter((r) => r.type === t) as (CarmenRecord & { type: T })[];

/** Drift of each written scan: corrupted laser pose ⊖ its TRUEPOS. */
function drifts(out: CarmenRecord[]): Pose2[] {
  const l = out.filter((r) => r.type === 'FLASER' || r.type === 'ROBOTLASER1') as (Laser | RobotLaser)[];
  const t = ofType(out, 'TRUEPOS');
  return l.map((r, i) => compose(r.laserPose, inverse(t[i]!.truePose)));
}

function expectPose(p: Pose2, q: Pose2, digits = 9): void {
  expect(p.x).toBeCloseTo(q.x, digits);
  expect(p.y).toBeCloseTo(q.y, digits);
  expect(wrapAngle(p.theta - q.theta)).toBeCloseTo(0, digits);
}

const std = (a: number[]): number => {
  const m = a.reduce((s, v) => s + v, 0) / a.length;
  return Math.sqrt(a.reduce((s, v) => s + (v - m) ** 2, 0) / a.length);
};

describe('log corrupt: the noise model of one increment', () => {
  const a: Pose2 = { x: 1, y: -2, theta: 0.4 };
  const incr = (dx: number, dy: number, turn: number): Pose2 => compose(a, { x: dx, y: dy, theta: turn });
  const samples = (b: Pose2, o: CorruptOptions, n = 20000): Pose2[] => {
    const rng = new Rng(7);
    return Array.from({ length: n }, () => corruptIncrement(a, b, o, rng));
  };

  it('heading noise has σ = rot·(|Δθ| + d) and leaves the distance driven as it was', () => {
    const b = incr(0.2, 0, 2); // d = 0.2 m, Δθ = 2 rad
    const out = samples(b, { ...NONE, rot: 0.1 });
    expect(std(out.map((p) => p.theta - 2)) / (0.1 * 2.2)).toBeCloseTo(1, 1);
    out.forEach((p) => expect(Math.hypot(p.x, p.y)).toBeCloseTo(0.2, 12));
  });

  it('distance noise has σ = trans·(d + 0.1 m/rad·|Δθ|) and leaves heading and direction as they were', () => {
    const b = incr(0.2, 0, 2);
    const out = samples(b, { ...NONE, trans: 0.1 });
    expect(std(out.map((p) => p.x - 0.2)) / (0.1 * 0.4)).toBeCloseTo(1, 1);
    out.forEach((p) => {
      expect(p.theta).toBe(2);
      expect(p.y).toBeCloseTo(0, 12);
    });
  });

  it('turning on the spot moves the robot nowhere, whatever the noise', () => {
    const out = samples(incr(0, 0, 1), { trans: 0.2, rot: 0.1, biasRadius: 0.05, biasBase: 0.05 }, 200);
    out.forEach((p) => {
      expect(p.x).toBe(0);
      expect(p.y).toBe(0);
      expect(Number.isFinite(p.theta)).toBe(true);
    });
    expect(std(out.map((p) => p.theta))).toBeGreaterThan(0.05);
  });

  it('the direction of travel turns by half the heading error (here from base bias alone)', () => {
    const b = incr(1, 0.5, 1);
    const p = corruptIncrement(a, b, { ...NONE, biasBase: 0.2, biasRadius: 0.1 }, new Rng(1));
    expect(p.theta).toBeCloseTo(1.2, 12);
    expect(Math.hypot(p.x, p.y)).toBeCloseTo(Math.hypot(1, 0.5) * 1.1, 12);
    expect(Math.atan2(p.y, p.x)).toBeCloseTo(Math.atan2(0.5, 1) + 0.1, 12);
  });

  it('a seed gives exactly the documented model: d′ = (d + σd·z2)(1 + biasRadius), Δθ′ = Δθ(1 + biasBase) + σθ·z1', () => {
    const o: CorruptOptions = { trans: 0.3, rot: 0.2, biasRadius: 0.05, biasBase: -0.1 };
    const b = incr(0.6, 0.8, 0.5); // d = 1
    for (const seed of [1, 2, 3, 4]) {
      const z = new Rng(seed);
      const z1 = z.gaussian(0, 1), z2 = z.gaussian(0, 1);
      const turnOut = 0.5 * 0.9 + 0.2 * 1.5 * z1;
      const dist = (1 + 0.3 * 1.05 * z2) * 1.05;
      const dir = Math.atan2(0.8, 0.6) + (turnOut - 0.5) / 2;
      const p = corruptIncrement(a, b, o, new Rng(seed));
      expectPose(p, { x: dist * Math.cos(dir), y: dist * Math.sin(dir), theta: turnOut }, 12);
    }
  });
});

describe('log corrupt: what is written', () => {
  it('ROBOTLASER1 lines are scans: each gets its TRUEPOS, and the robot pose the same drift as the laser', () => {
    const path = arc(6);
    const mount: Pose2 = { x: 0.2, y: 0, theta: 0 };
    const recs = path.map((p, i) => robotLaser(compose(p, mount), p, i));
    const out = feed(new OdometryCorrupter(new Rng(3)), recs);
    expect(out.map((r) => r.type)).toEqual(recs.flatMap(() => ['ROBOTLASER1', 'TRUEPOS']));
    const t = ofType(out, 'TRUEPOS');
    t.forEach((tp, i) => expect(tp.truePose).toEqual(recs[i]!.laserPose));
    const rl = ofType(out, 'ROBOTLASER1');
    const d = drifts(out);
    rl.forEach((r, i) => {
      expect(r.ranges).toEqual(recs[i]!.ranges);
      expectPose(r.robotPose, compose(d[i]!, path[i]!));
      expect(t[i]!.odomPose).toEqual(r.laserPose);
    });
    // The mount stays rigid: the corrupted laser pose is the corrupted robot pose ⊕ mount.
    rl.forEach((r) => expectPose(r.laserPose, compose(r.robotPose, mount)));
    expect(d.some((x) => Math.abs(x.theta) > 1e-3)).toBe(true);
  });

  it('TRUEPOS carries the input pose, stamp, host and logger stamp; the scan keeps ranges and stamps', () => {
    const recs = arc(5).map((p, i) => laser(p, 10 + i));
    const out = feed(new OdometryCorrupter(new Rng(5), { trans: 0.2, rot: 0.2 }), recs);
    ofType(out, 'TRUEPOS').forEach((t, i) => {
      expect(t).toMatchObject({ truePose: recs[i]!.laserPose, stamp: 10 + i, host: 'h', loggerStamp: 10 + i + 0.01 });
    });
    ofType(out, 'FLASER').forEach((f, i) => expect(f).toMatchObject({ ranges: recs[i]!.ranges, stamp: 10 + i, loggerStamp: 10 + i + 0.01, host: 'h' }));
  });

  it('each option changes only its part of the motion', () => {
    const path = arc(12);
    const run = (o: Partial<CorruptOptions>): Pose2[] => ofType(feed(new OdometryCorrupter(new Rng(9), { ...NONE, ...o }), path.map((p, i) => laser(p, i))), 'FLASER').map((f) => f.laserPose);
    const steps = (ps: Pose2[]) => ps.slice(1).map((p, i) => between(ps[i]!, p));
    const truth = steps(path);
    const check = (o: Partial<CorruptOptions>, sameLength: boolean, sameTurn: boolean) => {
      const s = steps(run(o));
      s.forEach((d, i) => {
        const same = (x: number, y: number, keep: boolean) => (keep ? expect(x).toBeCloseTo(y, 9) : undefined);
        same(Math.hypot(d.x, d.y), 0.3, sameLength);
        same(d.theta, truth[i]!.theta, sameTurn);
      });
      if (!sameLength) expect(s.some((d) => Math.abs(Math.hypot(d.x, d.y) - 0.3) > 1e-4)).toBe(true);
      if (!sameTurn) expect(s.some((d, i) => Math.abs(d.theta - truth[i]!.theta) > 1e-4)).toBe(true);
    };
    check({ trans: 0.1 }, false, true);
    check({ rot: 0.1 }, true, false);
    check({ biasRadius: 0.1 }, false, true);
    check({ biasBase: 0.1 }, true, false);
    run({}).forEach((p, i) => expectPose(p, path[i]!));
  });

  it('lines before the first scan come out at once, unchanged', () => {
    const c = new OdometryCorrupter(new Rng(1), { biasRadius: 0.5 });
    const o = odom({ x: 5, y: 6, theta: 1 }, 0);
    const r = laser({ x: 5, y: 6, theta: 1 }, 0.1, 'RLASER');
    expect(c.push(o)).toEqual([o]);
    expect(c.push(r)).toEqual([r]);
    expect(c.push({ type: 'COMMENT', text: 'x' })).toEqual([{ type: 'COMMENT', text: 'x' }]);
  });

  it('ODOM and RLASER between scans get the drift interpolated in time (x, y and heading)', () => {
    const path = arc(8);
    const recs: CarmenRecord[] = [];
    path.forEach((p, i) => {
      recs.push(laser(p, 2 * i));
      if (i + 1 < path.length) {
        recs.push(odom(compose(p, { x: 0.05, y: 0, theta: 0 }), 2 * i + 0.5)); // t = 0.25
        recs.push(laser(compose(p, { x: -0.1, y: 0.02, theta: Math.PI }), 2 * i + 1.5, 'RLASER')); // t = 0.75
        recs.push(odom(p, 2 * i - 1)); // stamped before the scan: t = 0
        recs.push(odom(p, 2 * i + 3)); // after the next scan: t = 1
      }
    });
    const out = feed(new OdometryCorrupter(new Rng(11), { trans: 0.1, rot: 0.1, biasRadius: 0.05, biasBase: 0.1 }), recs);
    expect(out.map((r) => r.type)).toEqual(recs.flatMap((r) => (r.type === 'FLASER' ? ['FLASER', 'TRUEPOS'] : [r.type])));
    const d = drifts(out);
    const lerp = (a: Pose2, b: Pose2, t: number): Pose2 => ({ x: a.x + (b.x - a.x) * t, y: a.y + (b.y - a.y) * t, theta: a.theta + wrapAngle(b.theta - a.theta) * t });
    let scan = -1;
    out.forEach((r, k) => {
      if (r.type === 'FLASER') scan++;
      if (r.type !== 'ODOM' && r.type !== 'RLASER') return;
      const input = recs[k - scan - 1] as Odom | Laser; // every scan added one TRUEPOS before this line
      const t = Math.min(1, Math.max(0, (input.stamp - 2 * scan) / 2));
      const drift = lerp(d[scan]!, d[scan + 1]!, t);
      if (r.type === 'ODOM') expectPose(r.pose, compose(drift, (input as Odom).pose));
      else {
        expectPose(r.laserPose, compose(drift, (input as Laser).laserPose));
        expectPose(r.odomPose, compose(drift, (input as Laser).odomPose));
      }
    });
    expect(d.some((x) => Math.abs(x.y) > 1e-3 && Math.abs(x.theta) > 1e-3)).toBe(true);
  });

  it('a line stamped like both surrounding scans (no time between them) gets the earlier drift', () => {
    const path = arc(3);
    const c = new OdometryCorrupter(new Rng(2), { biasRadius: 0.2, biasBase: 0.2 });
    const out = feed(c, [laser(path[0]!, 0), laser(path[1]!, 1), odom(path[1]!, 1), laser(path[2]!, 1)]);
    const o = ofType(out, 'ODOM')[0]!;
    expectPose(o.pose, compose(drifts(out)[1]!, path[1]!));
  });

  it('lines left after the last scan keep its drift', () => {
    const path = arc(3);
    const out = feed(new OdometryCorrupter(new Rng(2), { biasRadius: 0.2, biasBase: 0.2 }), [...path.map((p, i) => laser(p, i)), odom(path[2]!, 5)]);
    expect(out[out.length - 1]!.type).toBe('ODOM');
    expectPose(ofType(out, 'ODOM')[0]!.pose, compose(drifts(out)[2]!, path[2]!));
  });
});

describe('log corrupt: a fault filter', () => {
  /** Loses the scans whose index is in `lose`, moves the others' stamps and reports a shifted pose and halved ranges. */
  function filter(lose: number[]): LaserReportFilter & { seen: Pose2[] } {
    let i = -1;
    const seen: Pose2[] = [];
    return {
      seen,
      next(r) {
        i++;
        seen.push(r.odom);
        if (lose.includes(i)) return null;
        return { stamp: r.stamp + 0.25, odom: { ...r.odom, x: r.odom.x + 1 }, ranges: r.ranges.map((v) => v / 2) };
      },
    };
  }

  it('writes what the filter reports; TRUEPOS stays the input truth; lost scans leave no line and are counted', () => {
    const path = arc(6);
    const f = filter([2, 4]);
    const c = new OdometryCorrupter(new Rng(4), NONE, f);
    const out = feed(c, path.map((p, i) => laser(p, i)));
    expect(c.scans).toBe(4);
    expect(c.dropped).toBe(2);
    const kept = [0, 1, 3, 5];
    const fl = ofType(out, 'FLASER'), tp = ofType(out, 'TRUEPOS');
    expect(tp.map((t) => t.truePose)).toEqual(kept.map((k) => path[k]));
    fl.forEach((r, j) => {
      const k = kept[j]!;
      expect(r.stamp).toBe(k + 0.25);
      expect(tp[j]!.stamp).toBe(k + 0.25);
      expect(Array.from(r.ranges)).toEqual([0.5, 1, 1.5]);
      expectPose(r.laserPose, { ...f.seen[k]!, x: f.seen[k]!.x + 1 });
      expect(tp[j]!.odomPose).toEqual(r.laserPose);
    });
    // With no noise the filter sees the true poses, lost scans or not.
    f.seen.forEach((p, i) => expectPose(p, path[i]!));
  });

  it('counts scans without a filter too', () => {
    const c = new OdometryCorrupter(new Rng(4));
    feed(c, arc(7).map((p, i) => laser(p, i)));
    expect(c.scans).toBe(7);
    expect(c.dropped).toBe(0);
  });

  it('lines after a lost first scan keep their poses (no NaN) and come out before the next written scan', () => {
    const path = arc(3);
    const c = new OdometryCorrupter(new Rng(4), NONE, filter([0]));
    const o = odom(path[0]!, 0.5);
    expect(c.push(laser(path[0]!, 0))).toEqual([]);
    expect(c.push(o)).toEqual([]);
    const out = c.push(laser(path[1]!, 1));
    expect(out.map((r) => r.type)).toEqual(['ODOM', 'FLASER', 'TRUEPOS']);
    expect((out[0] as Odom).pose).toEqual(o.pose);
  });
});
