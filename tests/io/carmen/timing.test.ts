import { describe, expect, it } from 'vitest';
import { parseCarmenText } from '../../../src/io/carmen/reader.js';
import { formatCarmenRecord, writeCarmen } from '../../../src/io/carmen/format.js';
import { robotStepRecords } from '../../../src/io/carmen/robot-records.js';
import { isLaserRecord, laserRecordToScan } from '../../../src/io/carmen/scan.js';
import type { CarmenError } from '../../../src/io/carmen/types.js';
import type { Scan } from '../../../src/core/types.js';

function lds(stamp: number, timeIncrement: number): Scan {
  const ranges = Float32Array.from({ length: 360 }, (_, i) => 1 + i / 1000);
  return { stamp, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges, timeIncrement, scanTime: 0.2 };
}

async function scansOf(text: string): Promise<Scan[]> {
  return (await parseCarmenText(text)).filter(isLaserRecord).map((r) => laserRecordToScan(r).scan);
}

describe('beam timing in CARMEN logs', () => {
  it('round-trips what each revolution of a rumbo log says about its beams, exactly', async () => {
    // A swept revolution, a clockwise one (negative increment), then an instantaneous one.
    const steps = [lds(0.2, 0.2 / 360), lds(0.4, -1 / 1801), lds(0.6, 0)];
    const recs = steps.flatMap((scan) => robotStepRecords({ scan, odometry: { x: 0, y: 0, theta: 0 }, tv: 0, rv: 0, host: 'rumbo-sim' }));
    let text = '';
    await writeCarmen(recs, (t) => {
      text += t;
    });
    expect(text).toMatch(/^PARAM rumbo_laser_timing 0.0005555555555555556 0.2 0.2 rumbo-sim 0.2$/m);
    const back = await scansOf(text);
    expect(back.map((s) => s.timeIncrement ?? 0)).toEqual([0.2 / 360, -1 / 1801, 0]);
    expect(back.map((s) => s.scanTime ?? 0)).toEqual([0.2, 0.2, 0.2]);
    // Writing what was read gives the same text (the PARAM lines are records of their own).
    const again = (await parseCarmenText(text)).map(formatCarmenRecord).join('\n') + '\n';
    expect(again).toBe(text);
  });

  it('applies one timing line to every front laser record after it, until the next one', async () => {
    const laser = (t: number): string => `ROBOTLASER1 0 0 6.28 0.0175 6 0.01 0 2 1 2 0 0 0 0 0 0 0 0 0 0 0 0 ${t} h ${t}`;
    const text = [
      laser(1),
      'PARAM rumbo_laser_timing 0.001 0.36',
      laser(2),
      'FLASER 2 1 2 0 0 0 0 0 0 3 h 3',
      'RLASER 2 1 2 0 0 0 0 0 0 3 h 3',
      laser(4),
      'PARAM rumbo_laser_timing 0 0',
      laser(5),
    ].join('\n');
    const recs = (await parseCarmenText(text)).filter(isLaserRecord);
    // Before any timing line, the rear laser (another sensor) and after `0 0`: instantaneous, as every old log is.
    expect(recs.map((r) => r.timing?.timeIncrement ?? 0)).toEqual([0, 0.001, 0.001, 0, 0.001, 0]);
  });

  it('reports a malformed timing line with its line and field, and goes on without it', async () => {
    for (const [value, field] of [['0.001', 'param_value'], ['x 0.2', 'time_increment'], ['0.001 -1', 'scan_time'], ['5 0.2', 'time_increment']] as const) {
      const text = `ODOM 0 0 0 0 0 0 1 h 1\nPARAM rumbo_laser_timing ${value}\nROBOTLASER1 0 0 6.28 0.0175 6 0.01 0 1 1 0 0 0 0 0 0 0 0 0 0 0 0 2 h 2\n`;
      await expect(parseCarmenText(text)).rejects.toThrow(new RegExp(`^line 2: PARAM: field '${field}'`));
      const errors: CarmenError[] = [];
      const recs = await parseCarmenText(text, { onError: (e) => errors.push(e) });
      expect(errors.map((e) => [e.line, e.field])).toEqual([[2, field]]);
      expect(recs.filter(isLaserRecord).map((r) => r.timing)).toEqual([undefined]);
    }
  });
});
