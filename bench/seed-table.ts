/**
 * `rumbo bench seed-table [--out-dir DIR] [--datasets DIR] [--seed 1] [--tour-seconds 300]`
 *
 * The table of docs/seed-slam.md: odometry vs SeedSlam on the local and revisit relative-motion errors
 * (Kümmerle et al. 2009) and ATE, for
 *   - a tour of the seed floor in simulation (rooms 2 → corridor → 1 → 3 → 2, driven by a
 *     waypoint follower on the true pose; recorded as a CARMEN log with the simulator's
 *     default noisy odometry and TRUEPOS), and
 *   - the three shared datasets corrupted by `rumbo log corrupt --seed 1` (defaults).
 * The logs it makes are left in --out-dir, so every row can be re-checked with the CLI:
 *   rumbo slam --log DIR/<name>.log.gz --out p.tsv && rumbo eval --log DIR/<name>.log.gz --est p.tsv
 * (the ACES rows use --max-range 50: that log writes 50 m for "no return").
 */
import { existsSync, mkdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import type { Point2, Pose2 } from '../src/core/pose.js';
import { Rng } from '../src/core/rng.js';
import { scoreTrajectory, type TrajectoryScore } from '../src/eval/index.js';
import { OdometryCorrupter } from '../src/io/carmen/corrupt.js';
import { createCarmenFileWriter, readCarmenFileEntries } from '../src/io/carmen/node.js';
import { laserRecordToScan } from '../src/io/carmen/scan.js';
import { collectLogTrajectories } from '../src/io/carmen/trajectory.js';
import type { CarmenRecord } from '../src/io/carmen/types.js';
import { getPreset } from '../src/scene/presets.js';
import { SimRobot } from '../src/sim/sim-robot.js';
import { createSlam } from '../src/slam/index.js';
import { sharedDir } from './lib/shared-data.js';


async function writeLog(path: string, records: Iterable<CarmenRecord> | AsyncIterable<CarmenRecord>): Promise<void> {
  const w = createCarmenFileWriter(path);
  for await (const r of records) await w.write(r);
  await w.close();
}

/**
 * The seed-floor tour: through the door of room 2 into the corridor, west into room 1, back
 * and east into room 3, through the door between rooms 3 and 2, back to the start. Scene
 * world frame [m]; see src/scene/presets.ts (doors at x 1.0–1.9, 4.6–5.5, 8.2–9.1 on
 * y = 1.5, and y 3.6–4.5 on x = 6.5).
 */
const TOUR: Point2[] = [
  { x: 5.05, y: 2.6 }, { x: 5.05, y: 0.75 }, { x: 1.45, y: 0.75 }, { x: 1.45, y: 2.4 }, { x: 1.75, y: 4.2 },
  { x: 2.6, y: 4.6 }, { x: 1.45, y: 2.4 }, { x: 1.45, y: 0.75 }, { x: 8.65, y: 0.75 }, { x: 8.65, y: 2.4 },
  { x: 8.25, y: 4.6 }, { x: 7.3, y: 4.05 }, { x: 5.7, y: 4.05 }, { x: 5.0, y: 4.0 },
];

/**
 * Drives the tour with a small waypoint follower on the simulator's true pose (so the run
 * depends on the simulator only, not on any SLAM or planner), recording each LDS revolution as
 * ROBOTLASER1 (laser pose = the simulator's noisy odometry) + TRUEPOS, like `rumbo sim --log`.
 */
async function seedFloorTour(outDir: string, seed: number, maxSeconds: number): Promise<string> {
  const scene = getPreset('seed-floor')!;
  const robot = new SimRobot(scene, { seed });
  const records: CarmenRecord[] = [{ type: 'COMMENT', text: `rumbo bench seed-table: seed-floor tour, seed ${seed}, ROBOTLASER1 pose = odometry, TRUEPOS = world` }];
  const L = scene.robot.wheelBase;
  let k = 0;
  let collisions = 0;
  for (;;) {
    const s = await robot.next();
    if (s.kind !== 'scan') break;
    const t = s.truth!.pose;
    collisions = s.truth!.collisions;
    const st = { stamp: s.scan.stamp, host: 'rumbo-sim', loggerStamp: s.scan.stamp };
    const ranges = s.scan.ranges.map((r) => (Number.isFinite(r) ? r : s.scan.rangeMax));
    const odom = s.odometry.pose;
    records.push({
      type: 'ROBOTLASER1', laserType: 0, startAngle: s.scan.angleMin, fov: s.scan.angleIncrement * ranges.length,
      angularResolution: s.scan.angleIncrement, maxRange: s.scan.rangeMax, accuracy: 0.01, remissionMode: 0, ranges,
      remissions: new Float32Array(0), laserPose: odom, robotPose: odom, tv: 0, rv: 0, forwardSafetyDist: 0, sideSafetyDist: 0, turnAxis: 0, ...st,
    });
    records.push({ type: 'TRUEPOS', truePose: t, odomPose: odom, ...st });
    let goal = TOUR[k];
    while (goal && Math.hypot(goal.x - t.x, goal.y - t.y) < 0.12) goal = TOUR[++k];
    if (!goal || s.scan.stamp >= maxSeconds) break;
    const err = Math.atan2(Math.sin(Math.atan2(goal.y - t.y, goal.x - t.x) - t.theta), Math.cos(Math.atan2(goal.y - t.y, goal.x - t.x) - t.theta));
    // Turn on the spot when far off the bearing, else drive at 0.2 m/s steering towards it.
    const v = Math.abs(err) > 0.35 ? 0 : 0.2;
    const w = Math.max(-1.2, Math.min(1.2, 2 * err));
    robot.drive({ left: v - (w * L) / 2, right: v + (w * L) / 2 });
  }
  robot.stop();
  await robot.close();
  process.stderr.write(`seed-table: tour ${k >= TOUR.length ? 'complete' : `stopped at waypoint ${k}`}, ${(records.length / 2) | 0} scans, ${collisions} wall contacts\n`);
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

async function seedOnLog(path: string, maxRange: number, params: Record<string, unknown> = {}): Promise<{ est: Pose2[]; msMedian: number; corrected: number }> {
  const slam = createSlam('seed', params);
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
      datasets: { type: 'string', default: join(sharedDir(), 'datasets') },
      seed: { type: 'string', default: '1' },
      'tour-seconds': { type: 'string', default: '300' },
      'skip-tour': { type: 'boolean', default: false },
      ablation: { type: 'boolean', default: false },
    },
    strict: true,
  });
  const outDir = values['out-dir']!;
  mkdirSync(outDir, { recursive: true });
  const seed = Number(values.seed);
  const logs: { name: string; path: string; maxRange: number }[] = [];
  if (!values['skip-tour']) {
    logs.push({ name: 'seed-floor tour (sim)', path: await seedFloorTour(outDir, seed, Number(values['tour-seconds'])), maxRange: 80 });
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
  if (values.ablation) await ablation(logs);
}

/** The thesis's literal scheme and each improvement of docs/seed-slam.md, one at a time. */
const VARIANTS: [string, Record<string, unknown>][] = [
  ['thesis: raycast, point', { correspondence: 'raycast', residual: 'point', priorEnabled: false, calibrateOdometry: false }],
  ['raycast, line', { correspondence: 'raycast', priorEnabled: false, calibrateOdometry: false }],
  ['nearest, line', { priorEnabled: false, calibrateOdometry: false }],
  ['+ odometry prior', { calibrateOdometry: false }],
  ['+ calibration (default)', {}],
];

async function ablation(logs: { name: string; path: string; maxRange: number }[]): Promise<void> {
  const out = ['', 'Ablation: local trans [m] / local rot [deg] / ATE [m] (odometry first)', '', `| log | odometry | ${VARIANTS.map((v) => v[0]).join(' | ')} |`, `|---|---|${VARIANTS.map(() => '---').join('|')}|`];
  for (const l of logs) {
    const traj = await collectLogTrajectories(readCarmenFileEntries(l.path));
    const cell = (s: TrajectoryScore): string => `${s.local.trans.mean.toFixed(4)} / ${s.local.rot.mean.toFixed(2)} / ${s.ate.rmse.toFixed(3)}`;
    const cells = [cell(scoreTrajectory(traj.odometry, traj.truth!))];
    for (const [, params] of VARIANTS) {
      const { est } = await seedOnLog(l.path, l.maxRange, params);
      cells.push(cell(scoreTrajectory(est, traj.truth!)));
    }
    out.push(`| ${l.name} | ${cells.join(' | ')} |`);
  }
  process.stdout.write(out.join('\n') + '\n');
}
