/**
 * `rumbo bench seed-table [--out-dir DIR] [--datasets DIR] [--seed 1] [--tour-seconds 300]`
 *
 * The table of issue 3: odometry vs SeedSlam on the local and revisit relative-motion errors
 * (Kümmerle et al. 2009) and ATE, for
 *   - a tour of the seed floor in simulation (GridPlanner driving through rooms 1, 2, 3, the
 *     corridor and back to the start, GridSlam in the loop; recorded as a CARMEN log with
 *     the simulator's noisy odometry and TRUEPOS), and
 *   - the three shared datasets corrupted by `rumbo log corrupt --seed 1` (defaults).
 * The logs it makes are left in --out-dir, so every row can be re-checked with the CLI:
 *   rumbo slam --log DIR/<name>.log.gz --out p.tsv && rumbo eval --log DIR/<name>.log.gz --est p.tsv
 * (the ACES rows use --max-range 50: that log writes 50 m for "no return").
 */
import { existsSync, mkdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import type { Point2, Pose2 } from '../src/core/pose.js';
import { Rng } from '../src/core/rng.js';
import { scoreTrajectory, type TrajectoryScore } from '../src/eval/index.js';
import { OdometryCorrupter } from '../src/io/carmen/corrupt.js';
import { createCarmenFileWriter, readCarmenFileEntries } from '../src/io/carmen/node.js';
import { laserRecordToScan } from '../src/io/carmen/scan.js';
import { collectLogTrajectories } from '../src/io/carmen/trajectory.js';
import type { CarmenRecord } from '../src/io/carmen/types.js';
import { getPreset } from '../src/io/scene/presets.js';
import { Pilot, worldToMap } from '../src/pilot/pilot.js';
import { CarmenRecorder } from '../src/pilot/recorder.js';
import { createPlanner } from '../src/planner/index.js';
import { SimRobot } from '../src/sim/sim-robot.js';
import { createSlam, type SlamName } from '../src/slam/index.js';

const repo = join(dirname(fileURLToPath(import.meta.url)), '..');

async function writeLog(path: string, records: Iterable<CarmenRecord> | AsyncIterable<CarmenRecord>): Promise<void> {
  const w = createCarmenFileWriter(path);
  for await (const r of records) await w.write(r);
  await w.close();
}

/** Drives the seed-floor tour and writes it as a log; returns the log path. */
async function seedFloorTour(outDir: string, seed: number, maxSeconds: number, driveSlam: SlamName): Promise<string> {
  const scene = getPreset('seed-floor')!;
  const tour: Point2[] = [...(scene.rooms ?? []).map((r) => ({ x: r.x, y: r.y })), { x: scene.start.x, y: scene.start.y }];
  const records: CarmenRecord[] = [{ type: 'COMMENT', text: `seed-floor tour, seed ${seed}: rooms ${(scene.rooms ?? []).map((r) => r.name).join(', ')}, start` }];
  const recorder = new CarmenRecorder((r) => records.push(r), scene.robot);
  recorder.header();
  const robot = new SimRobot(scene, { seed });
  const pilot = new Pilot({
    robot,
    slam: createSlam(driveSlam),
    planner: createPlanner('grid', scene.robot),
    goal: worldToMap(scene.start, tour[0]!),
    worldFromMap: scene.start,
    stopOnCollision: false,
    onFrame: (f, raw) => recorder.frame(f, raw),
  });
  let k = 0;
  let last = -1;
  for (;;) {
    const f = await pilot.step();
    if (f.outcome && f.step !== last) {
      last = f.step;
      process.stderr.write(`seed-table: tour goal ${k} ${f.outcome.kind} at ${f.time.toFixed(1)} s\n`);
      if (++k >= tour.length) break;
      pilot.setGoal(worldToMap(scene.start, tour[k]!));
    }
    if (f.time >= maxSeconds) break;
  }
  await robot.close();
  const path = join(outDir, 'seed-floor-tour.log.gz');
  await writeLog(path, records);
  return path;
}

async function corrupt(src: string, dst: string, seed: number): Promise<void> {
  const c = new OdometryCorrupter(new Rng(seed));
  async function* out(): AsyncGenerator<CarmenRecord> {
    for await (const { record } of readCarmenFileEntries(src)) yield* c.push(record);
    yield* c.finish();
  }
  await writeLog(dst, out());
}

async function seedOnLog(path: string, maxRange: number): Promise<{ est: Pose2[]; msMedian: number; corrected: number }> {
  const slam = createSlam('seed');
  const ms: number[] = [];
  let corrected = 0;
  for await (const { record } of readCarmenFileEntries(path)) {
    if (record.type !== 'FLASER' && record.type !== 'ROBOTLASER1') continue;
    const { scan, odometry } = laserRecordToScan(record, { maxRange });
    const u = slam.update(scan, odometry);
    ms.push(u.info.elapsedMs);
    if (u.info.corrected) corrected++;
  }
  ms.sort((a, b) => a - b);
  return { est: slam.trajectory(), msMedian: ms[Math.floor(ms.length / 2)] ?? NaN, corrected };
}

interface Row {
  name: string;
  scans: number;
  odo: TrajectoryScore;
  seed: TrajectoryScore;
  msMedian: number;
  corrected: number;
}

function fmt(s: TrajectoryScore): string[] {
  const t = (x: number): string => (Number.isNaN(x) ? '–' : x.toFixed(4));
  const r = (x: number): string => (Number.isNaN(x) ? '–' : x.toFixed(2));
  return [`${t(s.local.trans.mean)} ± ${t(s.local.trans.std)}`, `${r(s.local.rot.mean)} ± ${r(s.local.rot.std)}`, `${t(s.revisit.trans.mean)} ± ${t(s.revisit.trans.std)}`, `${r(s.revisit.rot.mean)} ± ${r(s.revisit.rot.std)}`, t(s.ate.rmse)];
}

function beats(a: TrajectoryScore, b: TrajectoryScore): boolean {
  const lt = (x: number, y: number): boolean => x < y || (Number.isNaN(x) && Number.isNaN(y));
  return lt(a.local.trans.mean, b.local.trans.mean) && lt(a.local.rot.mean, b.local.rot.mean) && lt(a.revisit.trans.mean, b.revisit.trans.mean) && lt(a.revisit.rot.mean, b.revisit.rot.mean) && a.ate.rmse < b.ate.rmse;
}

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({
    args,
    options: {
      'out-dir': { type: 'string', default: join(tmpdir(), 'rumbo-seed-table') },
      datasets: { type: 'string', default: join(repo, '..', 'shared', 'datasets') },
      seed: { type: 'string', default: '1' },
      'tour-seconds': { type: 'string', default: '300' },
      'drive-slam': { type: 'string', default: 'grid' },
      'skip-tour': { type: 'boolean', default: false },
    },
    strict: true,
  });
  const outDir = values['out-dir']!;
  mkdirSync(outDir, { recursive: true });
  const seed = Number(values.seed);
  const logs: { name: string; path: string; maxRange: number }[] = [];
  if (!values['skip-tour']) {
    logs.push({ name: 'seed-floor tour (sim)', path: await seedFloorTour(outDir, seed, Number(values['tour-seconds']), values['drive-slam'] as SlamName), maxRange: 80 });
  }
  for (const [name, file, maxRange] of [
    ['ACES', 'aces-corrected.log.gz', 50],
    ['Intel', 'intel-corrected.log.gz', 80],
    ['FR079', 'freiburg-079-corrected.log.gz', 80],
  ] as const) {
    const src = join(values.datasets!, file);
    if (!existsSync(src)) {
      process.stderr.write(`seed-table: ${src} missing, row skipped\n`);
      continue;
    }
    const dst = join(outDir, file.replace('-corrected.log.gz', `-corrupt-seed${seed}.log.gz`));
    await corrupt(src, dst, seed);
    logs.push({ name: `${name} (corrupt --seed ${seed})`, path: dst, maxRange });
  }
  const rows: Row[] = [];
  for (const l of logs) {
    process.stderr.write(`seed-table: SeedSlam on ${l.path}\n`);
    const traj = await collectLogTrajectories(readCarmenFileEntries(l.path));
    if (!traj.truth) throw new Error(`${l.path}: no TRUEPOS`);
    const { est, msMedian, corrected } = await seedOnLog(l.path, l.maxRange);
    rows.push({ name: l.name, scans: est.length, odo: scoreTrajectory(traj.odometry, traj.truth), seed: scoreTrajectory(est, traj.truth), msMedian, corrected });
  }
  const out: string[] = [
    `Seed SLAM vs odometry (local: consecutive scans; revisit: scans ≥ 100 apart within 2 m; trans m, rot deg, mean ± std; ATE RMSE m after rigid alignment)`,
    `logs in ${outDir}`,
    '',
    '| log | scans | estimate | local trans | local rot | revisit trans | revisit rot | ATE | beats odometry on all |',
    '|---|---:|---|---|---|---|---|---:|---|',
  ];
  for (const r of rows) {
    out.push(`| ${r.name} | ${r.scans} | odometry | ${fmt(r.odo).join(' | ')} | |`);
    out.push(`| | | SeedSlam | ${fmt(r.seed).join(' | ')} | ${beats(r.seed, r.odo) ? 'yes' : 'NO'} |`);
  }
  out.push('', ...rows.map((r) => `${r.name}: SeedSlam corrected ${r.corrected}/${r.scans} scans, median ${r.msMedian.toFixed(2)} ms/scan, revisit pairs ${r.seed.revisit.count}`));
  process.stdout.write(out.join('\n') + '\n');
}
