import { describe, expect, it } from 'vitest';
import { OdometryCorrupter } from '../../../src/io/carmen/corrupt.js';
import { collectLogTrajectories } from '../../../src/io/carmen/trajectory.js';
import { Rng } from '../../../src/core/rng.js';
import { between, type Pose2 } from '../../../src/core/pose.js';
import type { CarmenRecord } from '../../../src/io/carmen/types.js';

function flaser(p: Pose2, stamp: number): CarmenRecord {
  return { type: 'FLASER', ranges: new Float32Array([1, 2]), laserPose: p, odomPose: p, stamp, host: 'h', loggerStamp: stamp };
}
function odom(p: Pose2, stamp: number): CarmenRecord {
  return { type: 'ODOM', pose: p, tv: 0, rv: 0, accel: 0, stamp, host: 'h', loggerStamp: stamp };
}

/** A square drive: 4 sides of 10 steps of 0.25 m, turning 90° at each corner. */
function square(): Pose2[] {
  const out: Pose2[] = [];
  let x = 0, y = 0, th = 0;
  for (let side = 0; side < 4; side++) {
    for (let i = 0; i < 10; i++) {
      out.push({ x, y, theta: th });
      x += 0.25 * Math.cos(th);
      y += 0.25 * Math.sin(th);
    }
    th += Math.PI / 2;
  }
  out.push({ x, y, theta: Math.atan2(Math.sin(th), Math.cos(th)) });
  return out;
}

function run(opts: ConstructorParameters<typeof OdometryCorrupter>[1], seed = 1, withOdom = false): CarmenRecord[] {
  const c = new OdometryCorrupter(new Rng(seed), opts);
  const out: CarmenRecord[] = [];
  const sq = square();
  sq.forEach((p, i) => {
    out.push(...c.push(flaser(p, i)));
    const q = sq[i + 1];
    if (withOdom && q) out.push(...c.push(odom({ x: (p.x + q.x) / 2, y: (p.y + q.y) / 2, theta: p.theta }, i + 0.5)));
  });
  out.push(...c.finish());
  return out;
}

const poses = (recs: CarmenRecord[], type: 'FLASER' | 'TRUEPOS'): Pose2[] =>
  recs.flatMap((r) => (r.type === 'FLASER' && type === 'FLASER' ? [r.laserPose] : r.type === 'TRUEPOS' && type === 'TRUEPOS' ? [r.truePose] : []));

describe('log corrupt', () => {
  it('with no noise and no bias changes nothing but adds TRUEPOS after each scan', () => {
    const out = run({ trans: 0, rot: 0, biasRadius: 0, biasBase: 0 });
    const f = poses(out, 'FLASER'), t = poses(out, 'TRUEPOS');
    expect(t).toEqual(square());
    f.forEach((p, i) => {
      expect(p.x).toBeCloseTo(square()[i]!.x, 9);
      expect(p.y).toBeCloseTo(square()[i]!.y, 9);
    });
    expect(out.map((r) => r.type).slice(0, 4)).toEqual(['FLASER', 'TRUEPOS', 'FLASER', 'TRUEPOS']);
  });

  it('radius bias scales every translation, base bias every rotation', () => {
    const out = run({ trans: 0, rot: 0, biasRadius: 0.1, biasBase: 0.2 });
    const f = poses(out, 'FLASER');
    const d = between(f[0]!, f[1]!);
    expect(Math.hypot(d.x, d.y)).toBeCloseTo(0.275, 9);
    const turn = between(f[9]!, f[10]!).theta;
    expect(turn).toBeCloseTo((Math.PI / 2) * 1.2, 9);
  });

  it('drifts with noise, is reproducible for a seed and different for another', () => {
    const a = poses(run({}), 'FLASER'), b = poses(run({}), 'FLASER'), c = poses(run({}, 2), 'FLASER');
    expect(a).toEqual(b);
    expect(a).not.toEqual(c);
    const end = a[a.length - 1]!, truthEnd = square()[square().length - 1]!;
    expect(Math.hypot(end.x - truthEnd.x, end.y - truthEnd.y)).toBeGreaterThan(0.05);
    expect(a[0]).toEqual(square()[0]); // drift starts at zero
  });

  it('moves ODOM lines with the drift interpolated between the surrounding scans', () => {
    const out = run({ trans: 0, rot: 0, biasRadius: 0.1, biasBase: 0 }, 1, true);
    const lasers = out.filter((r) => r.type === 'FLASER') as Extract<CarmenRecord, { type: 'FLASER' | 'RLASER' }>[];
    const odoms = out.filter((r) => r.type === 'ODOM') as Extract<CarmenRecord, { type: 'ODOM' }>[];
    // On the first straight side, an ODOM halfway between scans i and i + 1 (in space and time)
    // stays halfway between the corrupted scans.
    for (let i = 0; i < 8; i++) {
      expect(odoms[i]!.pose.x).toBeCloseTo((lasers[i]!.laserPose.x + lasers[i + 1]!.laserPose.x) / 2, 9);
    }
  });

  it('refuses a log that already has TRUEPOS lines', () => {
    const c = new OdometryCorrupter(new Rng(1));
    expect(() => c.push({ type: 'TRUEPOS', truePose: { x: 0, y: 0, theta: 0 }, odomPose: { x: 0, y: 0, theta: 0 }, stamp: 0, host: 'h', loggerStamp: 0 })).toThrow(/already/);
  });

  it('pairs each scan with its TRUEPOS when reading the trajectories back', async () => {
    const out = run({});
    async function* entries() {
      for (const [i, record] of out.entries()) yield { line: i + 1, record };
    }
    const t = await collectLogTrajectories(entries());
    expect(t.truth).toEqual(square());
    expect(t.odometry).toEqual(poses(out, 'FLASER'));
    expect(t.lines[0]).toBe(1);
  });
});
