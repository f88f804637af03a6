/**
 * `rumbo bench grid-table [--engines seed,grid] [--datasets aces,intel,freiburg-079]`:
 * the table of docs/grid-slam.md. Each shared dataset is corrupted with `rumbo log corrupt --seed 1`
 * (defaults), then odometry, SeedSlam and GridSlam are scored with src/eval (Kümmerle-style
 * local and revisit relative errors, ATE). Prints a markdown table; never passes or fails.
 */
import { parseArgs } from 'node:util';
import type { TrajectoryScore } from '../src/eval/index.js';
import { createSlam, type SlamName } from '../src/slam/index.js';
import { corruptedPath, DATASETS, loadLog, odometryScore, runEngine, type Dataset } from './_grid-common.js';

function row(dataset: string, who: string, s: TrajectoryScore, extra: string): string {
  return `| ${dataset} | ${who} | ${s.local.trans.mean.toFixed(4)} | ${s.local.rot.mean.toFixed(3)} | ${s.revisit.trans.mean.toFixed(4)} | ${s.revisit.rot.mean.toFixed(3)} | ${s.ate.rmse.toFixed(3)} | ${extra} |`;
}

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({
    args,
    options: { engines: { type: 'string', default: 'seed,grid' }, datasets: { type: 'string', default: DATASETS.join(',') } },
    strict: true,
  });
  const engines = values.engines!.split(',') as SlamName[];
  const datasets = values.datasets!.split(',') as Dataset[];
  const lines = [
    '| dataset | trajectory | local [m] | local [°] | revisit [m] | revisit [°] | ATE [m] | time |',
    '|---|---|---|---|---|---|---|---|',
  ];
  process.stdout.write(lines.join('\n') + '\n');
  for (const d of datasets) {
    if (!DATASETS.includes(d)) throw new Error(`unknown dataset '${d}' (have ${DATASETS.join(', ')})`);
    const log = await loadLog(corruptedPath(d), d);
    process.stdout.write(row(d, 'odometry (corrupted)', odometryScore(log), '') + '\n');
    for (const e of engines) {
      let line: string;
      try {
        const r = runEngine(createSlam(e), log);
        line = row(d, e === 'grid' ? 'GridSlam' : 'SeedSlam', r.score, `${r.seconds.toFixed(1)} s (${(log.duration / r.seconds).toFixed(0)}× real time)`);
      } catch (err) {
        line = `| ${d} | ${e} | failed: ${(err as Error).message} |||||||`;
      }
      process.stdout.write(line + '\n');
    }
  }
  process.stdout.write('local: consecutive scans; revisit: scan pairs ≥ 100 apart whose true poses are within 2 m (src/eval); mean errors.\n');
}
