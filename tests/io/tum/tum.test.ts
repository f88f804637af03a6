import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { detectTrajectoryFormat, formatTum, parseTum } from '../../../src/io/tum/index.js';
import { evoAccepts } from './evo-grammar.js';

const pose = fc.record({
  stamp: fc.double({ min: 0, max: 2e9, noNaN: true }),
  pose: fc.record({ x: fc.double({ min: -1e4, max: 1e4, noNaN: true }), y: fc.double({ min: -1e4, max: 1e4, noNaN: true }), theta: fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }) }),
});

describe('TUM trajectories', () => {
  it('writes what evo reads: 8 single-space fields, # comments, planar quaternions of unit norm', () => {
    fc.assert(
      fc.property(fc.array(pose, { minLength: 1, maxLength: 20 }), (poses) => {
        const text = formatTum(poses, ['made by a test', 'second comment']);
        const r = evoAccepts(text);
        if (!r.ok) throw new Error(r.why);
        expect(r.rows).toHaveLength(poses.length);
        r.rows.forEach((row, i) => {
          const [t, x, y, z, qx, qy, qz, qw] = row as [number, number, number, number, number, number, number, number];
          expect(t).toBeCloseTo(poses[i]!.stamp, 6);
          expect([x, y, z, qx, qy]).toEqual([expect.closeTo(poses[i]!.pose.x, 5), expect.closeTo(poses[i]!.pose.y, 5), 0, 0, 0]);
          expect(Math.hypot(qz, qw)).toBeCloseTo(1, 8);
          expect(Math.cos(2 * Math.atan2(qz, qw) - poses[i]!.pose.theta)).toBeCloseTo(1, 8);
        });
      }),
    );
  });

  it('reads back what it writes, and TUM files from elsewhere (tabs, blank lines, unnormalised quaternions)', () => {
    fc.assert(
      fc.property(fc.array(pose, { minLength: 1, maxLength: 20 }), (poses) => {
        const back = parseTum(formatTum(poses));
        back.forEach((b, i) => {
          expect(b.stamp).toBeCloseTo(poses[i]!.stamp, 6);
          expect(Math.cos(b.pose.theta - poses[i]!.pose.theta)).toBeCloseTo(1, 8);
        });
      }),
    );
    const other = parseTum('# from another tool\n\n1.5\t1 2 0.3   0 0 0.7071068 0.7071068\n2.0 0 0 0 0 0 2 0\n');
    expect(other[0]!.pose).toEqual({ x: 1, y: 2, theta: expect.closeTo(Math.PI / 2, 6) });
    expect(Math.abs(other[1]!.pose.theta)).toBeCloseTo(Math.PI, 9);
  });

  it('names the line and field of bad input', () => {
    expect(() => parseTum('1 2 3 4 5 6 7\n')).toThrow(/^line 1: expected 8 fields \(timestamp tx ty tz qx qy qz qw\), got 7$/);
    expect(() => parseTum('# c\n1 2 3 4 5 6 7 8\n1 2 x 4 5 6 7 8\n')).toThrow(/^line 3: field 'ty': expected a number, got 'x'$/);
    expect(() => parseTum('1 0 0 0 0 0 0 0\n')).toThrow(/^line 1: quaternion \(qx qy qz qw\) is zero$/);
  });

  it("tells rumbo's TSV from TUM by the field count, and says so when it is neither", () => {
    expect(detectTrajectoryFormat('# index\tstamp\tx\ty\ttheta\n0\t0.2\t1\t2\t0.5\n')).toBe('tsv');
    expect(detectTrajectoryFormat(formatTum([{ stamp: 1, pose: { x: 0, y: 0, theta: 0 } }]))).toBe('tum');
    expect(() => detectTrajectoryFormat('# x\n1,2,3\n')).toThrow(/^line 2: 1 fields: neither rumbo's TSV \(5: index stamp x y theta\) nor TUM \(8: /);
    expect(() => detectTrajectoryFormat('# only a comment\n')).toThrow(/no poses/);
  });
});
