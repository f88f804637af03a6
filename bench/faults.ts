/**
 * `rumbo bench faults [--datasets aces,intel,freiburg-079,sim-long] [--profiles none,stall,…] [--seeds 1,2,3]
 *  [--engines seed,grid] [--dir DIR] [--summary]`
 *
 * Every odometry-fault profile of `rumbo log corrupt --faults` on every shared
 * dataset and several seeds, scored for the log's odometry, SeedSlam and GridSlam (local and
 * revisit relative errors after Kümmerle et al. 2009, ATE) with the time per scan. The logs are
 * made in-process by the same command a user runs (left in --dir, so any row can be re-checked:
 * `rumbo slam --log DIR/<row>.log --engine grid --out p.tsv && rumbo eval --log DIR/<row>.log --est p.tsv`).
 * Prints figures and the rows that miss the targets; never passes or fails.
 */
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import type { TrajectoryScore } from '../src/eval/index.js';
import { run as logCommand } from '../src/cli/commands/log.js';
import { FAULT_PROFILE_NAMES, FAULT_PROFILES, driftNoise, turnSignFor, type FaultProfileName } from '../src/sim/odometry-faults.js';
import { createCarmenFileWriter } from '../src/io/carmen/node.js';
import { runMission } from '../src/pilot/mission.js';
import { makeScene } from '../src/scene/defaults.js';
import type { Scene } from '../src/scene/types.js';
import { createSlam, sensorNoiseOptions, type SlamName } from '../src/slam/index.js';
import { DATASET_DIR, DATASETS, loadLog, odometryScore, runEngine, type Dataset } from './_grid-common.js';

/** The targets for GridSlam on faulty odometry (docs/grid-slam.md): mean local and revisit errors. */
const TARGET = { localM: 0.03, localDeg: 0.5, revisitM: 0.1, revisitDeg: 1.0 };

/**
 * The long-range log the shared datasets lack: a 36 × 20 m hall with partitions and pillars seen
 * by a 361-beam laser reaching 40 m at 5 Hz (the class of the SICK log: more beams, ten
 * times the LDS's reach, so every scan inserts and matches far more cells).
 */
export const LONG_RANGE = 'sim-long';
type BenchDataset = Dataset | typeof LONG_RANGE;
const BENCH_DATASETS: readonly BenchDataset[] = [...DATASETS, LONG_RANGE];

function longRangeScene(): Scene {
  const W = 36, H = 20;
  const walls: [number, number, number, number][] = [
    [0, 0, W, 0], [W, 0, W, H], [W, H, 0, H], [0, H, 0, 0],
    // A wall down the middle from the west end: the way to the goal goes round its east end
    // and comes back on the other side, about a metre from the way out (revisits, loop closure).
    [0, 10, 30, 10],
    // Partitions half across each lane: the far walls come and go behind them.
    [15, 0, 15, 5], [15, H, 15, 15],
  ];
  // Pillars: 0.4 m squares.
  for (const cx of [6, 12, 21, 27]) for (const cy of [3.5, 16.5]) walls.push([cx - 0.2, cy - 0.2, cx + 0.2, cy - 0.2], [cx + 0.2, cy - 0.2, cx + 0.2, cy + 0.2], [cx + 0.2, cy + 0.2, cx - 0.2, cy + 0.2], [cx - 0.2, cy + 0.2, cx - 0.2, cy - 0.2]);
  return makeScene({
    name: 'Long-range hall',
    walls,
    start: { x: 2, y: 6, theta: 0 },
    goal: { x: 2, y: 14 },
    lidar: { beams: 361, rangeMax: 40, rateHz: 5 },
  });
}

/** A run through the hall with the true pose driving (so the route is the same for every profile), its reports faulted, as a CARMEN log. */
export async function longRangeLog(path: string, profile: FaultProfileName, seed: number): Promise<void> {
  let scene = longRangeScene();
  const p = FAULT_PROFILES[profile];
  scene = { ...scene, noise: { ...scene.noise, odometry: driftNoise(scene.noise.odometry, p.drift, turnSignFor(seed)).noise } };
  const writer = createCarmenFileWriter(path);
  let pending: Promise<void> = Promise.resolve();
  const r = await runMission(scene, {
    planner: 'grid',
    slam: 'oracle',
    seed,
    faults: p.faults,
    maxSeconds: 600,
    skipShortest: true,
    log: (rec) => {
      pending = pending.then(() => writer.write(rec));
    },
  });
  await pending;
  await writer.close();
  if (r.outcome !== 'reached') throw new Error(`long-range run ${profile} seed ${seed}: ${r.outcome} (${r.reason})`);
}

export interface Row {
  dataset: BenchDataset;
  profile: FaultProfileName;
  seed: number;
  who: string;
  s: TrajectoryScore;
  msPerScan: number;
  realTime: number;
  peakMB?: number;
}

function fmt(r: Row): string {
  const s = r.s;
  const t = r.msPerScan > 0 ? `${r.msPerScan.toFixed(2)} ms (${r.realTime.toFixed(0)}×)` : '';
  return `| ${r.dataset} | ${r.profile} | ${r.seed} | ${r.who} | ${s.local.trans.mean.toFixed(4)} | ${s.local.rot.mean.toFixed(3)} | ${s.revisit.trans.mean.toFixed(4)} | ${s.revisit.rot.mean.toFixed(3)} | ${s.ate.rmse.toFixed(3)} | ${t} |`;
}

function list<T extends string>(v: string, allowed: readonly T[], what: string): T[] {
  const out = v.split(',').map((x) => x.trim()) as T[];
  for (const x of out) if (!allowed.includes(x)) throw new Error(`unknown ${what} '${x}' (have: ${allowed.join(', ')})`);
  return out;
}

/**
 * What misses the targets: GridSlam's absolute bounds, and any engine worse than odometry. A run
 * whose route never came back to a place (no revisit pair: 100 scans apart within 2 m) has no
 * revisit figure, and its revisit targets are not judged (NaN is no miss, and no pass).
 */
export function misses(r: Row, odo: TrajectoryScore): string[] {
  const out: string[] = [];
  const s = r.s;
  const revisits = Number.isFinite(s.revisit.trans.mean);
  if (r.who === 'GridSlam') {
    if (!(s.local.trans.mean <= TARGET.localM)) out.push(`local ${s.local.trans.mean.toFixed(4)} m`);
    if (!(s.local.rot.mean <= TARGET.localDeg)) out.push(`local ${s.local.rot.mean.toFixed(3)}°`);
    if (revisits && !(s.revisit.trans.mean <= TARGET.revisitM)) out.push(`revisit ${s.revisit.trans.mean.toFixed(4)} m`);
    if (revisits && !(s.revisit.rot.mean <= TARGET.revisitDeg)) out.push(`revisit ${s.revisit.rot.mean.toFixed(3)}°`);
  }
  if (revisits && !(s.revisit.trans.mean <= odo.revisit.trans.mean)) out.push(`revisit ${s.revisit.trans.mean.toFixed(3)} m worse than odometry's ${odo.revisit.trans.mean.toFixed(3)}`);
  if (revisits && !(s.revisit.rot.mean <= odo.revisit.rot.mean)) out.push(`revisit ${s.revisit.rot.mean.toFixed(2)}° worse than odometry's ${odo.revisit.rot.mean.toFixed(2)}`);
  if (!(s.ate.rmse <= odo.ate.rmse)) out.push(`ATE ${s.ate.rmse.toFixed(3)} worse than odometry's ${odo.ate.rmse.toFixed(3)}`);
  return out;
}

/**
 * Mean of the seeds' figures that exist (a seed whose route never came back has no revisit
 * figure), and over how many of the seeds when not all of them: "0.1230 (2 of 3 seeds)".
 */
export function seedMean(values: readonly number[], digits: number): string {
  const have = values.filter((v) => Number.isFinite(v));
  if (have.length === 0) return 'NaN';
  const m = (have.reduce((a, v) => a + v, 0) / have.length).toFixed(digits);
  return have.length === values.length ? m : `${m} (${have.length} of ${values.length} seeds)`;
}

interface Options {
  datasets: BenchDataset[];
  profiles: FaultProfileName[];
  engines: SlamName[];
  seeds: number[];
  dir: string;
  summary: boolean;
}

function parse(args: string[]): Options {
  const { values } = parseArgs({
    args,
    options: {
      datasets: { type: 'string', default: BENCH_DATASETS.join(',') },
      profiles: { type: 'string', default: FAULT_PROFILE_NAMES.join(',') },
      seeds: { type: 'string', default: '1,2,3' },
      engines: { type: 'string', default: 'seed,grid' },
      dir: { type: 'string', default: '/tmp/rumbo-faults-bench' },
      summary: { type: 'boolean', default: false },
    },
    strict: true,
  });
  const seeds = values.seeds!.split(',').map((x) => {
    const n = Number(x);
    if (!Number.isInteger(n)) throw new Error(`--seeds: expected whole numbers, got '${x}'`);
    return n;
  });
  return {
    datasets: list(values.datasets!, BENCH_DATASETS, 'dataset'),
    profiles: list(values.profiles!, FAULT_PROFILE_NAMES, 'profile'),
    engines: list(values.engines!, ['seed', 'grid'] as const, 'engine') as SlamName[],
    seeds,
    dir: values.dir!,
    summary: values.summary!,
  };
}

const HEADER = [
  '| dataset | faults | seed | trajectory | local [m] | local [°] | revisit [m] | revisit [°] | ATE [m] | CPU time per scan (× real time) |',
  '|---|---|---|---|---|---|---|---|---|---|',
];

const engineLabel = (e: SlamName): string => (e === 'grid' ? 'GridSlam' : 'SeedSlam');

/** One log: made by `rumbo log corrupt --faults`, scored for odometry and each engine. */
async function runOne(o: Options, dataset: BenchDataset, profile: FaultProfileName, seed: number): Promise<Row[]> {
  const path = join(o.dir, `${dataset}-${profile}-seed${seed}.log`);
  if (dataset === LONG_RANGE) await longRangeLog(path, profile, seed);
  else {
    const code = await logCommand(['corrupt', '--in', join(DATASET_DIR, `${dataset}-corrected.log.gz`), '--out', path, '--seed', String(seed), '--faults', profile, '--quiet']);
    if (code !== 0) throw new Error(`rumbo log corrupt failed for ${path}`);
  }
  const log = await loadLog(path, dataset);
  const rows: Row[] = [{ dataset, profile, seed, who: 'odometry', s: odometryScore(log), msPerScan: 0, realTime: 0 }];
  for (const e of o.engines) {
    // The simulator's log: its laser's noise is known (the app tells GridSlam alike); a shared log's is not.
    const r = runEngine(createSlam(e, dataset === LONG_RANGE ? sensorNoiseOptions(e, longRangeScene().noise.lidar) : {}), log);
    // CPU time, not wall time: the machine is shared, and the target is one core's throughput.
    rows.push({ dataset, profile, seed, who: engineLabel(e), s: r.score, msPerScan: (1000 * r.cpuSeconds) / log.scans.length, realTime: log.duration / r.cpuSeconds, peakMB: r.peakRssMB });
  }
  return rows;
}

/** Mean over seeds per dataset × profile × trajectory: the table for docs/grid-slam.md. */
function printMeans(o: Options, all: Row[]): void {
  process.stdout.write('\nmean over seeds ' + o.seeds.join(',') + ':\n' + HEADER.map((h) => h.replace('| seed ', '').replace('|---|---|---|', '|---|---|')).join('\n') + '\n');
  for (const dataset of o.datasets) {
    for (const profile of o.profiles) {
      for (const who of ['odometry', ...o.engines.map(engineLabel)]) {
        const rs = all.filter((r) => r.dataset === dataset && r.profile === profile && r.who === who);
        const m = (f: (s: TrajectoryScore) => number): number => rs.reduce((a, r) => a + f(r.s), 0) / rs.length;
        const seeds = (f: (s: TrajectoryScore) => number, digits: number): string => seedMean(rs.map((r) => f(r.s)), digits);
        const ms = rs.reduce((a, r) => a + r.msPerScan, 0) / rs.length;
        const rt = rs.reduce((a, r) => a + r.realTime, 0) / rs.length;
        const t = ms > 0 ? `${ms.toFixed(2)} ms (${rt.toFixed(0)}×)` : '';
        process.stdout.write(
          `| ${dataset} | ${profile} | ${who} | ${m((s) => s.local.trans.mean).toFixed(4)} | ${m((s) => s.local.rot.mean).toFixed(3)} | ${seeds((s) => s.revisit.trans.mean, 4)} | ${seeds((s) => s.revisit.rot.mean, 3)} | ${m((s) => s.ate.rmse).toFixed(3)} | ${t} |\n`,
        );
      }
    }
  }
}

export async function run(args: string[]): Promise<void> {
  const o = parse(args);
  mkdirSync(o.dir, { recursive: true });
  if (!o.summary) process.stdout.write(HEADER.join('\n') + '\n');
  const all: Row[] = [];
  const missed: string[] = [];
  for (const dataset of o.datasets) {
    for (const profile of o.profiles) {
      for (const seed of o.seeds) {
        const rows = await runOne(o, dataset, profile, seed);
        const odo = rows[0]!.s;
        for (const r of rows) {
          all.push(r);
          if (!o.summary) process.stdout.write(fmt(r) + '\n');
          const m = r.who === 'odometry' ? [] : misses(r, odo);
          if (m.length) missed.push(`${dataset} ${profile} seed ${seed} ${r.who}: ${m.join(', ')}`);
        }
      }
    }
  }
  printMeans(o, all);
  process.stdout.write(
    `\ntargets: GridSlam local ≤ ${TARGET.localM} m and ≤ ${TARGET.localDeg}°, revisit ≤ ${TARGET.revisitM} m and ≤ ${TARGET.revisitDeg}° (means, each seed); ` +
      `SeedSlam and GridSlam revisit and ATE never worse than odometry.\n`,
  );
  const unjudged = all.filter((r) => r.who === 'odometry' && !Number.isFinite(r.s.revisit.trans.mean)).length;
  if (unjudged > 0) process.stdout.write(`${unjudged} run(s) never came back to a place (no revisit pair: 100 scans apart within 2 m): revisit targets not judged there.\n`);
  const peak = Math.max(0, ...all.map((r) => r.peakMB ?? 0));
  process.stdout.write(`peak RSS of the bench process: ${peak.toFixed(0)} MB\n`);
  process.stdout.write(missed.length ? `${missed.length} run(s) miss a target:\n${missed.map((m) => '  ' + m).join('\n')}\n` : 'every run meets the targets\n');
}
