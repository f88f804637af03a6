import { describe, expect, it } from 'vitest';
import { gzipSync } from 'fflate';
import fc from 'fast-check';
import { parseCarmenText, readCarmen, readCarmenEntries } from '../../../src/io/carmen/reader.js';
import { formatCarmenRecord, writeCarmen } from '../../../src/io/carmen/format.js';
import { CarmenParseError, parseCarmenLine } from '../../../src/io/carmen/parse.js';
import { laserGeometry, laserRecordToScan } from '../../../src/io/carmen/scan.js';
import { readCarmenFile } from '../../../src/io/carmen/node.js';
import { datasetPath } from '../../../bench/lib/shared-data.js';
import type { CarmenError, CarmenRecord } from '../../../src/io/carmen/types.js';

const FLASER = 'FLASER 4 1.5 2.25 81.91 3 0.1 0.2 0.3 0.1 0.2 0.3 12.5 host 12.6';
const LOG = [
  '# message formats defined: PARAM SYNC ODOM FLASER RLASER TRUEPOS',
  'PARAM robot_frontlaser_offset -0.04 1071078718.462495 merci 1071078718.462494',
  'PARAM robot_use_laser on nohost 0',
  'ODOM 1 2 0.5 0.3 -0.1 0 12.4 host 12.41',
  FLASER,
  'RLASER 2 4 5 1 2 3 4 5 6 12.5 host 12.6',
  'TRUEPOS 1 2 3 4 5 6 12.5 host 12.6',
  'ROBOTLASER1 0 -1.5708 3.14159 0.0174533 81.9 0.01 0 3 1 2 3 0 0.5 0.6 0.7 0.4 0.5 0.6 0.2 0.01 1 2 0.3 13 host 13.1',
  'NEFF 14.8386',
  '',
  'SYNC foo 1 2',
].join('\n');

async function* chunked(bytes: Uint8Array, size: number): AsyncGenerator<Uint8Array> {
  for (let i = 0; i < bytes.length; i += size) yield bytes.subarray(i, i + size);
}

describe('CARMEN reader', () => {
  it('reads every kind of line', async () => {
    const recs = await parseCarmenText(LOG);
    expect(recs.map((r) => r.type)).toEqual(['COMMENT', 'PARAM', 'PARAM', 'ODOM', 'FLASER', 'RLASER', 'TRUEPOS', 'ROBOTLASER1', 'OTHER', 'OTHER']);
    const f = recs[4] as Extract<CarmenRecord, { type: 'FLASER' | 'RLASER' }>;
    expect(Array.from(f.ranges)).toEqual([1.5, 2.25, Math.fround(81.91), 3]);
    expect(f.laserPose).toEqual({ x: 0.1, y: 0.2, theta: 0.3 });
    expect([f.stamp, f.host, f.loggerStamp]).toEqual([12.5, 'host', 12.6]);
    const p = recs[1] as Extract<CarmenRecord, { type: 'PARAM' }>;
    expect([p.name, p.value, p.stamp]).toEqual(['robot_frontlaser_offset', '-0.04', 1071078718.462495]);
    expect(recs[2]).toMatchObject({ name: 'robot_use_laser', value: 'on', host: 'nohost', stamp: 0 });
    const rl = recs[7] as Extract<CarmenRecord, { type: 'ROBOTLASER1' }>;
    expect(rl.ranges.length).toBe(3);
    expect(rl.robotPose).toEqual({ x: 0.4, y: 0.5, theta: 0.6 });
    expect(rl.turnAxis).toBe(0.3);
    expect(recs[8]).toEqual({ type: 'OTHER', name: 'NEFF', fields: ['14.8386'] });
  });

  it('detects gzip by its magic bytes and reads across any chunking', async () => {
    const plain = new TextEncoder().encode(LOG);
    const want = await parseCarmenText(LOG);
    for (const bytes of [plain, gzipSync(plain)]) {
      for (const size of [1, 7, 4096]) {
        const got: CarmenRecord[] = [];
        for await (const r of readCarmen(chunked(bytes, size))) got.push(r);
        expect(got).toEqual(want);
      }
    }
  });

  it('reads a web ReadableStream (what the browser File.stream() gives)', async () => {
    const bytes = gzipSync(new TextEncoder().encode(LOG));
    const stream = new ReadableStream<Uint8Array>({ start(c) { c.enqueue(bytes.subarray(0, 10)); c.enqueue(bytes.subarray(10)); c.close(); } });
    const got: CarmenRecord[] = [];
    for await (const r of readCarmen(stream)) got.push(r);
    expect(got).toEqual(await parseCarmenText(LOG));
  });

  it('numbers lines from 1, counting blank lines and CRLF', async () => {
    const lines: number[] = [];
    for await (const e of readCarmenEntries([new TextEncoder().encode('# a\r\n\r\nODOM 1 2 3 0 0 0 1 h 1\r\n')])) lines.push(e.line);
    expect(lines).toEqual([1, 3]);
  });
});

describe('CARMEN errors name the line and field', () => {
  const cases: [string, string, RegExp][] = [
    ['FLASER bad number', 'FLASER 2 1.0 x 0 0 0 0 0 0 1 h 1', /^line 3: FLASER: field 'range\[1\]': expected a number, got 'x'$/],
    ['FLASER short', 'FLASER 3 1 2 3 0 0', /^line 3: FLASER: field 'theta': missing/],
    ['FLASER bad count', 'FLASER -2 1 2', /^line 3: FLASER: field 'num_readings': expected a count/],
    ['FLASER too few ranges', 'FLASER 400 1 2', /^line 3: FLASER: field 'range\[2\]': missing: 400 values announced/],
    ['FLASER extra fields', FLASER + ' junk', /^line 3: FLASER: field 'extra\[0\]': unexpected extra fields from 'junk'/],
    ['RLASER', 'RLASER 1 1 a 0 0 0 0 0 1 h 1', /^line 3: RLASER: field 'x': expected a number, got 'a'/],
    ['ODOM', 'ODOM 1 2 three 0 0 0 1 h 1', /^line 3: ODOM: field 'theta': expected a number, got 'three'/],
    ['ODOM no stamp', 'ODOM 1 2 3 0 0 0', /^line 3: ODOM: field 'ipc_timestamp': missing/],
    ['TRUEPOS', 'TRUEPOS 1 2 3 4 5 six 1 h 1', /^line 3: TRUEPOS: field 'odom_theta': expected a number/],
    ['ROBOTLASER1', 'ROBOTLASER1 0 -1.57 3.14 0.017 81.9 0.01 0 2 1 2 1 9 0 0 0 0 0 0 0 0 1 2 q 13 h 13', /^line 3: ROBOTLASER1: field 'turn_axis': expected a number, got 'q'/],
    ['ROBOTLASER1 remissions', 'ROBOTLASER1 0 -1.57 3.14 0.017 81.9 0.01 0 1 1 x', /^line 3: ROBOTLASER1: field 'num_remissions': expected a number/],
    ['PARAM', 'PARAM', /^line 3: PARAM: field 'param_name': missing/],
    ['PARAM no value', 'PARAM name', /^line 3: PARAM: field 'param_value': missing/],
    ['garbage', '\u0000\u0001binary', /^line 3: field 'message_name': not a CARMEN message name/],
  ];
  for (const [what, line, re] of cases) {
    it(what, async () => {
      const text = `# header\nODOM 0 0 0 0 0 0 1 h 1\n${line}\nODOM 0 0 0 0 0 0 2 h 2\n`;
      await expect(parseCarmenText(text)).rejects.toThrow(re);
      // With onError the reader reports it and goes on: nothing else is lost.
      const errors: CarmenError[] = [];
      const recs = await parseCarmenText(text, { onError: (e) => errors.push(e) });
      expect(errors).toHaveLength(1);
      expect(errors[0]!.line).toBe(3);
      expect(recs.map((r) => r.type)).toEqual(['COMMENT', 'ODOM', 'ODOM']);
    });
  }

  it('throws a CarmenParseError carrying the structured error', () => {
    try {
      parseCarmenLine('ODOM 1 2', 1234);
      expect.unreachable();
    } catch (e) {
      expect(e).toBeInstanceOf(CarmenParseError);
      expect((e as CarmenParseError).error).toMatchObject({ line: 1234, kind: 'ODOM', field: 'theta' });
    }
  });
});

describe('CARMEN writer', () => {
  it('round-trips every record the reader makes', async () => {
    const recs = await parseCarmenText(LOG);
    const text = recs.map(formatCarmenRecord).join('\n');
    expect(await parseCarmenText(text)).toEqual(recs);
  });

  it('round-trips random laser and odometry records exactly (float32 ranges, double poses)', async () => {
    const pose = fc.record({ x: fc.double({ min: -1e4, max: 1e4, noNaN: true }), y: fc.double({ min: -1e4, max: 1e4, noNaN: true }), theta: fc.double({ min: -4, max: 4, noNaN: true }) });
    const ranges = fc.array(fc.float({ min: 0, max: 100, noNaN: true }), { maxLength: 400 }).map((a) => Float32Array.from(a));
    const flaser = fc.record({ ranges, laserPose: pose, odomPose: pose, stamp: fc.double({ min: 0, max: 2e9, noNaN: true }) })
      .map((r): CarmenRecord => ({ type: 'FLASER', ...r, host: 'h', loggerStamp: r.stamp }));
    const odom = fc.record({ pose, tv: fc.double({ min: -2, max: 2, noNaN: true }), stamp: fc.double({ min: 0, max: 2e9, noNaN: true }) })
      .map((r): CarmenRecord => ({ type: 'ODOM', pose: r.pose, tv: r.tv, rv: 0, accel: 0, stamp: r.stamp, host: 'nohost', loggerStamp: r.stamp }));
    await fc.assert(fc.asyncProperty(fc.array(fc.oneof(flaser, odom), { maxLength: 5 }), async (recs) => {
      let text = '';
      await writeCarmen(recs, (t) => { text += t; });
      const back = await parseCarmenText(text);
      expect(back.length).toBe(recs.length);
      back.forEach((b, i) => expect(formatCarmenRecord(b)).toBe(formatCarmenRecord(recs[i]!)));
      back.forEach((b, i) => expect(b).toEqual(recs[i]));
    }), { numRuns: 60 });
  });
});

describe('laser records as scans', () => {
  const rec = (n: number) => parseCarmenLine(`FLASER ${n} ${Array(n).fill('2').join(' ')} 1 2 0.5 1 2 0.5 7 h 7`, 1) as Extract<CarmenRecord, { type: 'FLASER' | 'RLASER' }>;
  it('180 beams: 1° apart from −90°; 181 and 361: both ends included; 360: 0.5°', () => {
    expect(laserGeometry(rec(180))).toEqual({ angleMin: -Math.PI / 2, angleIncrement: Math.PI / 180 });
    expect(laserGeometry(rec(181))).toEqual({ angleMin: -Math.PI / 2, angleIncrement: Math.PI / 180 });
    expect(laserGeometry(rec(361))).toEqual({ angleMin: -Math.PI / 2, angleIncrement: Math.PI / 360 });
    expect(laserGeometry(rec(360))).toEqual({ angleMin: -Math.PI / 2, angleIncrement: Math.PI / 360 });
  });

  it('turns no-return ranges into NaN and uses the laser pose as odometry', () => {
    const r = parseCarmenLine('FLASER 3 1.5 81.91 80 1 2 0.5 9 9 9 7 h 7', 1) as Extract<CarmenRecord, { type: 'FLASER' | 'RLASER' }>;
    const { scan, odometry } = laserRecordToScan(r);
    expect(scan.ranges[0]).toBe(1.5);
    expect(Number.isNaN(scan.ranges[1]!)).toBe(true);
    expect(Number.isNaN(scan.ranges[2]!)).toBe(true);
    expect(odometry).toEqual({ stamp: 7, pose: { x: 1, y: 2, theta: 0.5 } });
    expect(Number.isNaN(laserRecordToScan(r, { maxRange: 1 }).scan.ranges[0]!)).toBe(true);
  });

  it('ROBOTLASER1 carries its own angles', () => {
    const r = parseCarmenLine('ROBOTLASER1 0 -1 2 0.5 20 0.01 0 5 1 2 3 4 30 0 0 0 0 0 0 0 0 0 0 0 0 1 h 1', 1) as Extract<CarmenRecord, { type: 'ROBOTLASER1' }>;
    const { scan } = laserRecordToScan(r);
    expect([scan.angleMin, scan.angleIncrement, scan.rangeMax]).toEqual([-1, 0.5, 20]);
    expect(Number.isNaN(scan.ranges[4]!)).toBe(true);
  });
});

describe('the shared datasets', () => {
  const datasets: [string, number, number][] = [
    ['aces-corrected.log.gz', 440, 180],
    ['intel-corrected.log.gz', 910, 180],
    ['freiburg-079-corrected.log.gz', 4791, 360],
  ];
  for (const [file, scans, beams] of datasets) {
    it(`reads ${file} whole: ${scans} scans of ${beams} beams`, async () => {
      let n = 0;
      let other = 0;
      for await (const r of readCarmenFile(datasetPath(file))) {
        if (r.type === 'FLASER') {
          n++;
          expect(r.ranges.length).toBe(beams);
        } else if (r.type === 'OTHER') other++;
      }
      expect(n).toBe(scans);
      expect(other).toBe(scans); // one NEFF line per scan
    }, 30_000);
  }
});
