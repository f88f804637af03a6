/**
 * Shared by the GridSlam benchmarks: load a (corrupted) CARMEN log into memory, make the
 * corrupted copy if missing, run an engine over it and score the result with src/eval.
 */
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { SlamEngine } from '../src/core/contracts.js';
import type { Pose2 } from '../src/core/pose.js';
import type { Odometry, Scan } from '../src/core/types.js';
import { scoreTrajectory, type TrajectoryScore } from '../src/eval/index.js';
import { readCarmenFile, readCarmenFileEntries } from '../src/io/carmen/node.js';
import { laserRecordToScan } from '../src/io/carmen/scan.js';
import { collectLogTrajectories } from '../src/io/carmen/trajectory.js';

export const DATASETS = ['aces', 'intel', 'freiburg-079'] as const;
export type Dataset = (typeof DATASETS)[number];
export const DATASET_DIR = '/work/shared/datasets';

export interface LoadedLog {
  name: string;
  scans: Scan[];
  odometry: Odometry[];
  truth: Pose2[];
  duration: number;
}

/** Path of the corrupted copy of a shared dataset (made on first use with `rumbo log corrupt --seed N`, defaults). */
export function corruptedPath(name: Dataset, dir = '/tmp/rumbo-grid-bench', seed = 1): string {
  const out = join(dir, `${name}-seed${seed}.log`);
  if (existsSync(out)) return out;
  mkdirSync(dir, { recursive: true });
  const src = join(DATASET_DIR, `${name}-corrected.log.gz`);
  const cli = join(dirname(fileURLToPath(import.meta.url)), '..', 'bin', 'rumbo.js');
  execFileSync(process.execPath, [cli, 'log', 'corrupt', '--in', src, '--out', out, '--seed', String(seed)], { stdio: ['ignore', 'ignore', 'inherit'] });
  return out;
}

export async function loadLog(path: string, name = path): Promise<LoadedLog> {
  const scans: Scan[] = [];
  const odometry: Odometry[] = [];
  for await (const rec of readCarmenFile(path)) {
    if (rec.type !== 'FLASER' && rec.type !== 'ROBOTLASER1') continue;
    const { scan, odometry: o } = laserRecordToScan(rec);
    scans.push(scan);
    odometry.push(o);
  }
  const traj = await collectLogTrajectories(readCarmenFileEntries(path));
  if (!traj.truth) throw new Error(`${path}: no TRUEPOS lines`);
  const duration = scans.length > 1 ? scans[scans.length - 1]!.stamp - scans[0]!.stamp : 0;
  return { name, scans, odometry, truth: traj.truth, duration };
}

export interface RunResult {
  score: TrajectoryScore;
  seconds: number;
  /** CPU time of this process over the run [s]: on a busy machine, what one core of its own would take. */
  cpuSeconds: number;
  peakRssMB: number;
  corrected: number;
  info: Record<string, unknown>;
  /** update() times [ms], from each SlamUpdate.info.elapsedMs. */
  elapsedMs: number[];
}

export function runEngine(engine: SlamEngine, log: LoadedLog, onScan?: (i: number) => void): RunResult {
  let peak = process.memoryUsage().rss;
  let corrected = 0;
  let info: Record<string, unknown> = {};
  const elapsedMs: number[] = [];
  const t0 = performance.now();
  const c0 = process.cpuUsage();
  for (let i = 0; i < log.scans.length; i++) {
    const u = engine.update(log.scans[i]!, log.odometry[i]!);
    elapsedMs.push(u.info.elapsedMs);
    if (u.info.corrected) corrected++;
    info = u.info;
    if ((i & 63) === 0) peak = Math.max(peak, process.memoryUsage().rss);
    onScan?.(i);
  }
  const traj = engine.trajectory();
  const seconds = (performance.now() - t0) / 1000;
  const c = process.cpuUsage(c0);
  const cpuSeconds = (c.user + c.system) / 1e6;
  peak = Math.max(peak, process.memoryUsage().rss);
  return { score: scoreTrajectory(traj, log.truth), seconds, cpuSeconds, peakRssMB: peak / 2 ** 20, corrected, info, elapsedMs };
}

export function odometryScore(log: LoadedLog): TrajectoryScore {
  return scoreTrajectory(
    log.odometry.map((o) => o.pose),
    log.truth,
  );
}
