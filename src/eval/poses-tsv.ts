import type { Pose2 } from '../core/pose.js';

/**
 * The trajectory file `rumbo slam` writes and `rumbo eval` reads: one line per scan,
 * `index stamp x y theta` separated by tabs or spaces (metres, radians), lines starting with
 * '#' ignored.
 */
export interface StampedPose {
  index: number;
  stamp: number;
  pose: Pose2;
}

export const POSES_TSV_HEADER = '# index\tstamp\tx\ty\ttheta';

export function formatPoseLine(index: number, stamp: number, p: Pose2): string {
  return `${index}\t${stamp}\t${p.x.toFixed(6)}\t${p.y.toFixed(6)}\t${p.theta.toFixed(6)}`;
}

export function formatPosesTsv(poses: readonly StampedPose[]): string {
  return [POSES_TSV_HEADER, ...poses.map((p) => formatPoseLine(p.index, p.stamp, p.pose))].join('\n') + '\n';
}

/** Parses a poses file; throws `line N: field 'x': expected a number, got '…'` on bad input. */
export function parsePosesTsv(text: string): StampedPose[] {
  const out: StampedPose[] = [];
  const names = ['index', 'stamp', 'x', 'y', 'theta'] as const;
  const lines = text.split('\n');
  for (let k = 0; k < lines.length; k++) {
    const t = lines[k]!.trim();
    if (t === '' || t.startsWith('#')) continue;
    const parts = t.split(/\s+/);
    if (parts.length !== 5) throw new Error(`line ${k + 1}: expected 5 fields (index stamp x y theta), got ${parts.length}`);
    const v = parts.map((p, i) => {
      const x = Number(p);
      if (!Number.isFinite(x)) throw new Error(`line ${k + 1}: field '${names[i]}': expected a ${/^[+-]?(nan|inf(inity)?)$/i.test(p) ? 'finite ' : ''}number, got '${p.slice(0, 30)}'`);
      return x;
    });
    out.push({ index: v[0]!, stamp: v[1]!, pose: { x: v[2]!, y: v[3]!, theta: v[4]! } });
  }
  return out;
}
