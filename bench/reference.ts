/**
 * `rumbo bench reference [--datasets intel,aces] [--seed 1]`: how far a shared dataset's
 * corrected reference is from its own scans, next to GridSlam's trajectory on the same log. Each
 * pair of consecutive scans is aligned by point-to-line ICP (bench/lib/pair-icp.ts) from either
 * trajectory's relative pose; the figures are how far each relative pose is from where the scans
 * agree, and the point-to-line residual at it. Local errors are measured against the reference:
 * where the reference is off its scans by as much as GridSlam is off the reference, a local
 * target near that figure is near the reference's floor (docs/grid-slam.md, fifteenth round).
 */
import { parseArgs } from 'node:util';
import { angleDiff } from '../src/core/angle.js';
import { between, type Pose2 } from '../src/core/pose.js';
import { createSlam } from '../src/slam/index.js';
import { corruptedPath, DATASETS, loadLog, type Dataset } from './_grid-common.js';
import { alignPair } from './lib/pair-icp.js';

interface Side {
  rot: number[];
  trans: number[];
  residual: number[];
}

const mean = (v: number[]): number => v.reduce((s, x) => s + x, 0) / v.length;
const median = (v: number[]): number => [...v].sort((a, b) => a - b)[v.length >> 1]!;
const DEG = 180 / Math.PI;

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({ args, options: { datasets: { type: 'string', default: 'intel,aces' }, seed: { type: 'string', default: '1' } }, strict: true });
  const names = values.datasets!.split(',');
  for (const n of names) if (!(DATASETS as readonly string[]).includes(n)) throw new Error(`unknown dataset '${n}' (have: ${DATASETS.join(', ')})`);
  console.log('| dataset | trajectory | pairs | rotation off the scans, mean (median) [°] | translation off the scans, mean [m] | point-to-line residual [m] | against the reference, rotation mean [°] |');
  console.log('|---|---|---|---|---|---|---|');
  for (const name of names as Dataset[]) {
    const log = await loadLog(corruptedPath(name, undefined, Number(values.seed)), name);
    process.stderr.write(`${name}: GridSlam on ${log.scans.length} scans…\n`);
    const slam = createSlam('grid');
    for (let i = 0; i < log.scans.length; i++) slam.update(log.scans[i]!, log.odometry[i]!);
    const grid = slam.trajectory();
    const ref: Side = { rot: [], trans: [], residual: [] };
    const est: Side = { rot: [], trans: [], residual: [] };
    const vsRef: number[] = [];
    process.stderr.write(`${name}: aligning ${log.scans.length - 1} scan pairs…\n`);
    for (let i = 1; i < log.scans.length; i++) {
      const r = between(log.truth[i - 1]!, log.truth[i]!);
      const g = between(grid[i - 1]!, grid[i]!);
      const a = alignPair(log.scans[i - 1]!, log.scans[i]!, r);
      const b = alignPair(log.scans[i - 1]!, log.scans[i]!, g);
      if (!a || !b) continue;
      // Both judged against the optimum reached from the reference (the two agree where both converge).
      const add = (side: Side, p: Pose2, residual: number): void => {
        side.rot.push(Math.abs(angleDiff(p.theta, a.pose.theta)) * DEG);
        side.trans.push(Math.hypot(p.x - a.pose.x, p.y - a.pose.y));
        side.residual.push(residual);
      };
      add(ref, r, a.residualAtStart);
      add(est, g, b.residualAtStart);
      vsRef.push(Math.abs(angleDiff(g.theta, r.theta)) * DEG);
    }
    const row = (label: string, s: Side, against: string): string =>
      `| ${name} | ${label} | ${s.rot.length} | ${mean(s.rot).toFixed(3)} (${median(s.rot).toFixed(3)}) | ${mean(s.trans).toFixed(4)} | ${mean(s.residual).toFixed(4)} | ${against} |`;
    console.log(row('reference', ref, '–'));
    console.log(row('GridSlam', est, `${mean(vsRef).toFixed(3)} (median ${median(vsRef).toFixed(3)})`));
  }
}
