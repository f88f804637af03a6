/**
 * TUM RGB-D trajectory files, the format `evo` (evo_ape tum, evo_traj tum) reads:
 * one pose per line, `timestamp tx ty tz qx qy qz qw`, single spaces, no trailing space,
 * lines starting with '#' are comments (Sturm et al. 2012; evo's file_interface). A planar
 * pose (x, y, θ) is z = 0 and the quaternion of a yaw θ about +z: (0, 0, sin θ/2, cos θ/2).
 * Pure functions over text, so the app can use them too.
 */
import type { Pose2 } from '../../core/pose.js';

export interface TumPose {
  stamp: number;
  pose: Pose2;
}

/** Header comment rumbo writes (evo skips '#' lines). */
export const TUM_HEADER = '# timestamp tx ty tz qx qy qz qw';

/** Enough digits for nanosecond stamps on Unix times and micrometres on positions. */
function num(x: number, digits: number): string {
  // toFixed never gives exponent notation below 1e21; strip '-0' so the text is canonical.
  const s = x.toFixed(digits);
  return /^-0\.?0*$/.test(s) ? s.slice(1) : s;
}

export function formatTumLine(stamp: number, p: Pose2): string {
  const h = p.theta / 2;
  return [num(stamp, 9), num(p.x, 6), num(p.y, 6), '0', '0', '0', num(Math.sin(h), 9), num(Math.cos(h), 9)].join(' ');
}

export function formatTum(poses: readonly TumPose[], comments: readonly string[] = []): string {
  // eslint-disable-next-line no-control-regex -- control characters are what is replaced
  const head = [TUM_HEADER, ...comments.map((c) => `# ${c.replace(/[\x00-\x08\x0a-\x1f\x7f]/g, ' ')}`)];
  return [...head, ...poses.map((p) => formatTumLine(p.stamp, p.pose))].join('\n') + '\n';
}

const FIELDS = ['timestamp', 'tx', 'ty', 'tz', 'qx', 'qy', 'qz', 'qw'] as const;

/**
 * Parses a TUM file (any whitespace between fields is accepted, blank lines are skipped).
 * The yaw is the quaternion's rotation about +z. Throws `line N: …` naming the field.
 */
export function parseTum(text: string): TumPose[] {
  const out: TumPose[] = [];
  const lines = text.split('\n');
  for (let k = 0; k < lines.length; k++) {
    const t = lines[k]!.replace(/^\uFEFF/, '').trim();
    if (t === '' || t.startsWith('#')) continue;
    const parts = t.split(/\s+/);
    if (parts.length !== 8) throw new Error(`line ${k + 1}: expected 8 fields (${FIELDS.join(' ')}), got ${parts.length}`);
    const v = parts.map((p, i) => {
      const x = Number(p);
      if (!Number.isFinite(x)) throw new Error(`line ${k + 1}: field '${FIELDS[i]}': expected a ${/^[+-]?(nan|inf(inity)?)$/i.test(p) ? 'finite ' : ''}number, got '${p.slice(0, 30)}'`);
      return x;
    });
    const [stamp, x, y, , qx, qy, qz, qw] = v as [number, number, number, number, number, number, number, number];
    const n = Math.hypot(qx, qy, qz, qw);
    if (!(n > 1e-6)) throw new Error(`line ${k + 1}: quaternion (qx qy qz qw) is zero`);
    // Yaw of a (possibly unnormalised) quaternion.
    const theta = Math.atan2(2 * (qw * qz + qx * qy), qw * qw + qx * qx - qy * qy - qz * qz);
    out.push({ stamp, pose: { x, y, theta } });
  }
  return out;
}

export type TrajectoryFormat = 'tum' | 'tsv';

/**
 * Which trajectory format a text is, from its first data line's field count: 5 (`index stamp
 * x y theta`, rumbo's TSV) or 8 (TUM). Throws one line saying what it found otherwise.
 */
export function detectTrajectoryFormat(text: string): TrajectoryFormat {
  const lines = text.split('\n');
  for (let k = 0; k < lines.length; k++) {
    const t = lines[k]!.replace(/^\uFEFF/, '').trim();
    if (t === '' || t.startsWith('#')) continue;
    const n = t.split(/\s+/).length;
    if (n === 8) return 'tum';
    if (n === 5) return 'tsv';
    throw new Error(
      `line ${k + 1}: ${n} fields: neither rumbo's TSV (5: index stamp x y theta) nor TUM (8: ${FIELDS.join(' ')})`,
    );
  }
  throw new Error('no poses (only comments or blank lines)');
}
