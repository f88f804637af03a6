import { describe, expect, it } from 'vitest';
import type { Scan } from '../../../src/core/types.js';
import type { CarmenEntry } from '../../../src/io/carmen/reader.js';
import { parseCarmenText } from '../../../src/io/carmen/reader.js';
import { robotStepRecords } from '../../../src/io/carmen/robot-records.js';
import { laserGeometry, laserRecordToScan, type CarmenLaserRecord } from '../../../src/io/carmen/scan.js';
import { collectLogTrajectories, MAX_TRUEPOS_GAP_S } from '../../../src/io/carmen/trajectory.js';

const flaser = (ranges: number[], t = 1): string => `FLASER ${ranges.length} ${ranges.join(' ')} 1 2 0.5 1 2 0.5 ${t} h ${t}`;
const robotLaser = (maxRange: number, ranges: number[], t = 1): string =>
  `ROBOTLASER1 0 -1 2 0.5 ${maxRange} 0.01 0 ${ranges.length} ${ranges.join(' ')} 0 3 4 0.25 3 4 0.25 0 0 0 0 0 ${t} h ${t}`;

async function laser(line: string): Promise<CarmenLaserRecord> {
  const [r] = await parseCarmenText(line);
  return r as CarmenLaserRecord;
}

describe('CARMEN laser geometry', () => {
  it('FLASER beams span 180° from −90°: an odd count puts a beam at both ends, an even one steps π/n', async () => {
    const inc = async (n: number): Promise<number> => laserGeometry(await laser(flaser(Array.from({ length: n }, () => 1)))).angleIncrement;
    expect(await inc(181)).toBeCloseTo(Math.PI / 180, 12);
    expect(await inc(180)).toBeCloseTo(Math.PI / 180, 12);
    expect(await inc(360)).toBeCloseTo(Math.PI / 360, 12);
    expect(await inc(3)).toBeCloseTo(Math.PI / 2, 12);
    expect(await inc(2)).toBeCloseTo(Math.PI / 2, 12);
    expect(await inc(1)).toBeCloseTo(Math.PI, 12);
    expect(await inc(0)).toBeCloseTo(Math.PI, 12);
    expect(laserGeometry(await laser(flaser([1, 1]))).angleMin).toBeCloseTo(-Math.PI / 2, 12);
  });
});

describe('CARMEN laser record to scan', () => {
  it('ranges at the minimum are kept, at the maximum or beyond are no return (NaN); FLASER uses the option', async () => {
    const { scan, odometry } = laserRecordToScan(await laser(flaser([0.25, 0.5, 1, 4, 5, 6])), { minRange: 0.5, maxRange: 5 });
    expect(Array.from(scan.ranges)).toEqual([NaN, 0.5, 1, 4, NaN, NaN]);
    expect([scan.rangeMin, scan.rangeMax, scan.stamp]).toEqual([0.5, 5, 1]);
    expect(odometry).toEqual({ stamp: 1, pose: { x: 1, y: 2, theta: 0.5 } });
    expect(laserRecordToScan(await laser(flaser([79.5, 80, 81.9]))).scan.rangeMax).toBe(80);
    expect(Array.from(laserRecordToScan(await laser(flaser([79.5, 80, 81.9]))).scan.ranges)).toEqual([79.5, NaN, NaN]);
  });

  it('ROBOTLASER1 uses its own maximum range when smaller, and the option when it gives none (0)', async () => {
    const own = laserRecordToScan(await laser(robotLaser(4, [1, 3.5, 4, 4.5])), { maxRange: 10, minRange: 0.5 }).scan;
    expect(own.rangeMax).toBe(4);
    expect(Array.from(own.ranges)).toEqual([1, 3.5, NaN, NaN]);
    const none = laserRecordToScan(await laser(robotLaser(0, [1, 3.5, 4, 4.5])), { maxRange: 10, minRange: 0.5 }).scan;
    expect(none.rangeMax).toBe(10);
    expect(Array.from(none.ranges)).toEqual([1, 3.5, 4, 4.5]);
    expect([none.angleMin, none.angleIncrement]).toEqual([-1, 0.5]);
  });
});

describe('robot step records', () => {
  const scan: Scan = {
    stamp: 2.5,
    angleMin: -1,
    angleIncrement: 0.25,
    rangeMin: 0.1,
    rangeMax: 6,
    ranges: Float32Array.from([1, NaN, 2.5, Infinity]),
  };

  it('a missing return is written as the maximum range, and the field of view is beams × increment', () => {
    const recs = robotStepRecords({ scan, odometry: { x: 1, y: 2, theta: 0.5 }, truth: { x: 1.1, y: 2.1, theta: 0.4 }, tv: 0.3, rv: 0.1, host: 'r' });
    expect(recs.map((r) => r.type)).toEqual(['ODOM', 'PARAM', 'ROBOTLASER1', 'TRUEPOS']);
    const rl = recs[2] as Extract<CarmenLaserRecord, { type: 'ROBOTLASER1' }>;
    expect(Array.from(rl.ranges)).toEqual([1, 6, 2.5, 6]);
    expect(rl.fov).toBe(1);
    expect([rl.startAngle, rl.angularResolution, rl.maxRange, rl.stamp, rl.host]).toEqual([-1, 0.25, 6, 2.5, 'r']);
    expect(recs[1]).toMatchObject({ name: 'rumbo_laser_timing', value: '0 0' });
    expect(recs[3]).toMatchObject({ truePose: { x: 1.1, y: 2.1, theta: 0.4 }, odomPose: { x: 1, y: 2, theta: 0.5 } });
  });
});

describe('log trajectories', () => {
  const pose = (x: number): { x: number; y: number; theta: number } => ({ x, y: 0, theta: 0 });
  async function* log(lines: string[]): AsyncGenerator<CarmenEntry> {
    let n = 0;
    for (const l of lines) {
      n++;
      const [record] = await parseCarmenText(l);
      if (record) yield { line: n, record };
    }
  }
  const truepos = (x: number, t: number): string => `TRUEPOS ${x} 0 0 0 0 0 ${t} h ${t}`;
  const scanAt = (x: number, t: number): string => `FLASER 1 1 ${x} 0 0 ${x} 0 0 ${t} h ${t}`;
  const odom = (t: number): string => `ODOM 9 9 0 0 0 0 ${t} h ${t}`;

  it('one pose per front laser scan in log order, with its line; no TRUEPOS lines: no truth', async () => {
    const t = await collectLogTrajectories(log([odom(0), scanAt(1, 1), 'RLASER 1 1 0 0 0 0 0 0 1.5 h 1.5', robotLaser(0, [1], 2), odom(3)]));
    expect(t).toEqual({ stamps: [1, 2], lines: [2, 4], odometry: [pose(1), { x: 3, y: 4, theta: 0.25 }], truth: null });
  });

  it('each scan takes the nearest TRUEPOS, the later one on a tie or a repeated stamp', async () => {
    const t = await collectLogTrajectories(
      log([truepos(10, 0.5), scanAt(1, 1), truepos(11, 1.1), truepos(12, 1.75), scanAt(2, 2), truepos(13, 2.25), truepos(14, 3), truepos(15, 3), scanAt(3, 3), truepos(16, 3.2)]),
    );
    expect(t.truth).toEqual([pose(11), pose(13), pose(15)]);
    expect(t.lines).toEqual([2, 5, 9]);
  });

  it('a TRUEPOS exactly the largest gap away is taken; farther, the scan is reported by its line', async () => {
    expect(MAX_TRUEPOS_GAP_S).toBe(0.5);
    const ok = await collectLogTrajectories(log([scanAt(1, 1), truepos(7, 1.5)]));
    expect(ok.truth).toEqual([pose(7)]);
    await expect(collectLogTrajectories(log([odom(0), scanAt(1, 1), truepos(7, 1.625)]))).rejects.toThrow(
      new Error('line 2: scan at stamp 1 has no TRUEPOS within 0.5 s'),
    );
  });
});
