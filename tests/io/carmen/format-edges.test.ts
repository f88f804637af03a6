import { describe, expect, it } from 'vitest';
import { escapeLogText, formatCarmenRecord, writeCarmen } from '../../../src/io/carmen/format.js';
import { parseCarmenLine } from '../../../src/io/carmen/parse.js';
import type { CarmenRecord } from '../../../src/io/carmen/types.js';

type Laser = Extract<CarmenRecord, { type: 'FLASER' | 'RLASER' }>;
type RobotLaser = Extract<CarmenRecord, { type: 'ROBOTLASER1' }>;

const P = { x: 1, y: 2, theta: 0.5 };

function flaser(ranges: number[], extra: Partial<Laser> = {}): Laser {
  return { type: 'FLASER', ranges: Float32Array.from(ranges), laserPose: P, odomPose: P, stamp: 7, host: 'h', loggerStamp: 8, ...extra };
}

function robotLaser(ranges: number[], remissions: number[]): RobotLaser {
  return {
    type: 'ROBOTLASER1', laserType: 0, startAngle: -1.5, fov: 3, angularResolution: 0.5, maxRange: 80, accuracy: 0.01, remissionMode: 0,
    ranges: Float32Array.from(ranges), remissions: Float32Array.from(remissions), laserPose: P, robotPose: { x: 3, y: 4, theta: -1 },
    tv: 0.25, rv: -0.125, forwardSafetyDist: 0.5, sideSafetyDist: 0.25, turnAxis: 1, stamp: 7, host: 'h', loggerStamp: 8,
  };
}

/** Writes the record, reads the line back and returns both. */
function roundTrip(rec: CarmenRecord): { line: string; back: CarmenRecord | null } {
  const line = formatCarmenRecord(rec);
  return { line, back: parseCarmenLine(line, 1) };
}

describe('formatCarmenRecord: numbers', () => {
  it('writes nan, inf and -inf (as other CARMEN loggers do, not NaN/Infinity) in doubles', () => {
    const rec: CarmenRecord = { type: 'ODOM', pose: { x: NaN, y: Infinity, theta: -Infinity }, tv: NaN, rv: Infinity, accel: -Infinity, stamp: 1, host: 'h', loggerStamp: 1 };
    expect(formatCarmenRecord(rec)).toBe('ODOM nan inf -inf nan inf -inf 1 h 1');
    // rumbo's reader refuses them, naming the field.
    expect(() => parseCarmenLine(formatCarmenRecord(rec), 1)).toThrow(/'x'.*finite/);
  });

  it('writes nan, inf and -inf in float32 ranges and remissions too', () => {
    expect(formatCarmenRecord(flaser([NaN, Infinity, -Infinity, 1]))).toBe('FLASER 4 nan inf -inf 1 1 2 0.5 1 2 0.5 7 h 8');
    expect(formatCarmenRecord(robotLaser([], [-Infinity, NaN]))).toBe('ROBOTLASER1 0 -1.5 3 0.5 80 0.01 0 0 2 -inf nan 1 2 0.5 3 4 -1 0.25 -0.125 0.5 0.25 1 7 h 8');
  });

  it('keeps negative zero as -0 in doubles and ranges', () => {
    const { line, back } = roundTrip(flaser([-0, 0], { laserPose: { x: -0, y: 0, theta: -0 } }));
    expect(line).toBe('FLASER 2 -0 0 -0 0 -0 1 2 0.5 7 h 8');
    const b = back as Laser;
    expect(Object.is(b.laserPose.x, -0)).toBe(true);
    expect(Object.is(b.ranges[0], -0)).toBe(true);
    expect(Object.is(b.ranges[1], 0)).toBe(true);
  });

  it('writes ranges in the fewest digits that read back to the same float32', () => {
    const values = [0.1, 1 / 3, 81.91, 1e-7, 3.4e38, 1.17549435e-38, 1e-45, 12345.678, 2.5, -7.25, 16777217];
    const f = Float32Array.from(values);
    const { line, back } = roundTrip(flaser(values));
    const written = line.split(' ').slice(2, 2 + values.length);
    // Float32 value of 0.1 is 0.100000001490116…; its shortest float32 form is 0.1.
    expect(written.slice(0, 3)).toEqual(['0.1', '0.33333334', '81.91']);
    expect(written.slice(8)).toEqual(['2.5', '-7.25', '16777216']);
    written.forEach((w, i) => {
      expect(Math.fround(Number(w))).toBe(f[i]);
      // One digit fewer no longer reads back to the same float32 (when that is at least 3 digits).
      const digits = w.replace(/^-/, '').replace(/e.*$/, '').replace('.', '').replace(/^0+/, '').length;
      if (digits > 3) expect(Math.fround(Number(f[i]!.toPrecision(digits - 1)))).not.toBe(f[i]);
    });
    expect(Array.from((back as Laser).ranges)).toEqual(Array.from(f));
  });

  it('writes doubles in the shortest form that reads back exactly, very small and very large included', () => {
    const rec: CarmenRecord = {
      type: 'TRUEPOS', truePose: { x: 5e-324, y: -99999.99999999999, theta: 0.1 + 0.2 }, odomPose: { x: -1e-300, y: 1e-7, theta: -3.141592653589793 },
      stamp: 1234567890.123456, host: 'h', loggerStamp: 1.7976931348623157e308,
    };
    const { line, back } = roundTrip(rec);
    expect(line).toBe('TRUEPOS 5e-324 -99999.99999999999 0.30000000000000004 -1e-300 1e-7 -3.141592653589793 1234567890.123456 h 1.7976931348623157e+308');
    expect(back).toEqual(rec);
  });
});

describe('formatCarmenRecord: each record type', () => {
  it('FLASER / RLASER with no beams: the count 0 and no range field', () => {
    const { line, back } = roundTrip(flaser([], { type: 'RLASER' }));
    expect(line).toBe('RLASER 0 1 2 0.5 1 2 0.5 7 h 8');
    expect(back).toEqual(flaser([], { type: 'RLASER' }));
  });

  it('ROBOTLASER1: header, ranges, remissions, poses, velocities and stamps in order', () => {
    const rec = robotLaser([1.5, 2], [0.25]);
    const { line, back } = roundTrip(rec);
    expect(line).toBe('ROBOTLASER1 0 -1.5 3 0.5 80 0.01 0 2 1.5 2 1 0.25 1 2 0.5 3 4 -1 0.25 -0.125 0.5 0.25 1 7 h 8');
    expect(back).toEqual(rec);
  });

  it('ROBOTLASER1 with no ranges but remissions, and with ranges but no remissions', () => {
    const a = robotLaser([], [0.5, 0.75]);
    expect(formatCarmenRecord(a)).toBe('ROBOTLASER1 0 -1.5 3 0.5 80 0.01 0 0 2 0.5 0.75 1 2 0.5 3 4 -1 0.25 -0.125 0.5 0.25 1 7 h 8');
    expect(parseCarmenLine(formatCarmenRecord(a), 1)).toEqual(a);
    const b = robotLaser([4], []);
    expect(formatCarmenRecord(b)).toBe('ROBOTLASER1 0 -1.5 3 0.5 80 0.01 0 1 4 0 1 2 0.5 3 4 -1 0.25 -0.125 0.5 0.25 1 7 h 8');
    expect(parseCarmenLine(formatCarmenRecord(b), 1)).toEqual(b);
  });

  it('an empty host is written as nohost, a host with spaces as one token', () => {
    expect(formatCarmenRecord(flaser([1], { host: '' }))).toBe('FLASER 1 1 1 2 0.5 1 2 0.5 7 nohost 8');
    expect(formatCarmenRecord(flaser([1], { host: 'my robot\n' }))).toBe('FLASER 1 1 1 2 0.5 1 2 0.5 7 my_robot\\n 8');
  });

  it('comments: empty as a bare #, line breaks escaped so they stay one line', () => {
    expect(formatCarmenRecord({ type: 'COMMENT', text: '' })).toBe('#');
    expect(parseCarmenLine('#', 1)).toEqual({ type: 'COMMENT', text: '' });
    const line = formatCarmenRecord({ type: 'COMMENT', text: 'a\r\nb\tc\x00d\x7f' });
    expect(line).toBe('# a\\r\\nb\tc\\u0000d\\u007f');
    expect(line.split(/[\r\n]/)).toHaveLength(1);
    expect(parseCarmenLine(line, 1)).toEqual({ type: 'COMMENT', text: 'a\\r\\nb\tc\\u0000d\\u007f' });
  });

  it('escapeLogText leaves ordinary text alone and escapes each control character', () => {
    expect(escapeLogText('plain text, ünïcode')).toBe('plain text, ünïcode');
    expect(escapeLogText('\r')).toBe('\\r');
    expect(escapeLogText('\n\r\x1b')).toBe('\\n\\r\\u001b');
  });

  it('PARAM: an empty value is written as _, a stamp without host as nohost', () => {
    expect(formatCarmenRecord({ type: 'PARAM', name: 'robot_name', value: '' })).toBe('PARAM robot_name _');
    expect(formatCarmenRecord({ type: 'PARAM', name: 'a b', value: 'x y\nz' })).toBe('PARAM a_b x y\\nz');
    const stamped: CarmenRecord = { type: 'PARAM', name: 'p', value: 'v w', stamp: 5 };
    expect(formatCarmenRecord(stamped)).toBe('PARAM p v w 5 nohost 5');
    expect(parseCarmenLine(formatCarmenRecord(stamped), 1)).toEqual({ ...stamped, host: 'nohost', loggerStamp: 5 });
    const full: CarmenRecord = { type: 'PARAM', name: 'p', value: 'v', stamp: 5, host: 'h', loggerStamp: 6 };
    expect(formatCarmenRecord(full)).toBe('PARAM p v 5 h 6');
    expect(parseCarmenLine(formatCarmenRecord(full), 1)).toEqual(full);
  });

  it('OTHER: name alone, empty or spaced fields as single tokens', () => {
    expect(formatCarmenRecord({ type: 'OTHER', name: 'SYNC', fields: [] })).toBe('SYNC');
    const line = formatCarmenRecord({ type: 'OTHER', name: 'NEFF', fields: ['', 'a b', '3'] });
    expect(line).toBe('NEFF _ a_b 3');
    expect(parseCarmenLine(line, 1)).toEqual({ type: 'OTHER', name: 'NEFF', fields: ['_', 'a_b', '3'] });
  });
});

describe('writeCarmen', () => {
  const recs = (n: number): CarmenRecord[] => Array.from({ length: n }, (_, i) => ({ type: 'COMMENT', text: `c${i}` }));

  async function writes(n: number, batch: number): Promise<{ chunks: string[]; count: number }> {
    const chunks: string[] = [];
    const count = await writeCarmen(recs(n), (t) => { chunks.push(t); }, batch);
    return { chunks, count };
  }

  it('returns the number of records and writes them in batches of batchLines lines', async () => {
    const { chunks, count } = await writes(5, 2);
    expect(count).toBe(5);
    expect(chunks).toEqual(['# c0\n# c1\n', '# c2\n# c3\n', '# c4\n']);
  });

  it('a last full batch is not followed by an empty write', async () => {
    const { chunks, count } = await writes(4, 2);
    expect(count).toBe(4);
    expect(chunks).toEqual(['# c0\n# c1\n', '# c2\n# c3\n']);
  });

  it('no records: no write at all; batch of 1: one write per line', async () => {
    expect(await writes(0, 2)).toEqual({ chunks: [], count: 0 });
    expect((await writes(3, 1)).chunks).toEqual(['# c0\n', '# c1\n', '# c2\n']);
  });

  it('fewer records than a batch: one write, from an async source too, awaiting a slow sink', async () => {
    async function* gen(): AsyncGenerator<CarmenRecord> {
      yield* recs(3);
    }
    let text = '';
    const n = await writeCarmen(gen(), async (t) => {
      await new Promise((r) => setTimeout(r, 1));
      text += t;
    });
    expect(n).toBe(3);
    expect(text).toBe('# c0\n# c1\n# c2\n');
  });
});
