/**
 * `rumbo bench planners [--seeds 20] [--planners bug,grid] [--slams seed,grid] [--scenes a,b]
 *  [--max-seconds 600] [--motion-distortion scene|on|off] [--jsonl results.jsonl] [--from results.jsonl]`
 *
 * Both planners × both SLAMs over the presets and the generated scenarios, each over N noise
 * seeds; prints one table row per (scene, planner, slam): success rate (reached, or for the
 * enclosed goal: reported unreachable), runs with a collision, path length / shortest path
 * on the true map (reached runs), mean simulated and wall time, ATE. --jsonl appends every
 * run as it finishes (so a long bench can be resumed or tabled later with --from).
 */
import { appendFileSync, readFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { getPreset, PRESET_NAMES } from '../src/scene/presets.js';
import type { Scene } from '../src/scene/types.js';
import { runMission, type MissionResult, type MissionSlamName } from '../src/pilot/mission.js';
import type { PlannerName } from '../src/planner/index.js';
import { getScenario, SCENARIO_NAMES } from '../src/scene/scenarios.js';

export interface BenchScene {
  name: string;
  scene: Scene;
  reachable: boolean;
}

export function benchScenes(): BenchScene[] {
  return [
    ...PRESET_NAMES.map((n) => ({ name: n, scene: getPreset(n)!, reachable: true })),
    ...SCENARIO_NAMES.map((n) => {
      const s = getScenario(n);
      return { name: n, scene: s.scene, reachable: s.reachable };
    }),
  ];
}

export interface RunRow {
  scene: string;
  planner: string;
  slam: string;
  seed: number;
  reachable: boolean;
  outcome: string;
  reason: string;
  collisions: number;
  pathLengthM: number;
  shortestPathM: number | null;
  simSeconds: number;
  wallSeconds: number;
  ateRmseM: number;
  finalGoalDistanceM: number;
}

function success(r: RunRow): boolean {
  return r.reachable ? r.outcome === 'reached' : r.outcome === 'unreachable' && r.simSeconds <= 600;
}

const mean = (xs: number[]): number => (xs.length ? xs.reduce((a, b) => a + b, 0) / xs.length : NaN);
const f = (x: number, d = 2): string => (Number.isFinite(x) ? x.toFixed(d) : '–');

export function table(rows: RunRow[]): string {
  const groups = new Map<string, RunRow[]>();
  for (const r of rows) {
    const k = `${r.scene}|${r.planner}|${r.slam}`;
    if (!groups.has(k)) groups.set(k, []);
    groups.get(k)!.push(r);
  }
  const out = [
    '| scene | planner | slam | runs | success | collision runs | path / shortest | sim s | wall s | ATE m | failures |',
    '|---|---|---|---|---|---|---|---|---|---|---|',
  ];
  for (const [k, rs] of groups) {
    const [scene, planner, slam] = k.split('|');
    const ok = rs.filter(success);
    const reached = rs.filter((r) => r.outcome === 'reached' && r.shortestPathM);
    const ratio = mean(reached.map((r) => r.pathLengthM / r.shortestPathM!));
    const fails = new Map<string, number>();
    for (const r of rs) if (!success(r)) fails.set(r.outcome, (fails.get(r.outcome) ?? 0) + 1);
    out.push(
      `| ${scene} | ${planner} | ${slam} | ${rs.length} | ${f((100 * ok.length) / rs.length, 0)} % | ${rs.filter((r) => r.collisions > 0).length} | ${f(ratio)} | ${f(mean(rs.map((r) => r.simSeconds)), 1)} | ${f(mean(rs.map((r) => r.wallSeconds)), 2)} | ${f(mean(rs.map((r) => r.ateRmseM)), 3)} | ${[...fails].map(([o, n]) => `${o} ×${n}`).join(', ')} |`,
    );
  }
  return out.join('\n');
}

/** One mission as a table row (a thrown error is a row too, so a long bench keeps going). */
async function runOne(s: BenchScene, planner: PlannerName, slam: MissionSlamName, seed: number, maxSeconds: number, distortion?: boolean): Promise<RunRow> {
  const base = { scene: s.name, planner, slam, seed, reachable: s.reachable };
  try {
    const r: MissionResult = await runMission(s.scene, { planner, slam, seed, maxSeconds, ...(distortion !== undefined ? { motionDistortion: distortion } : {}) });
    return {
      ...base,
      outcome: r.outcome,
      reason: r.reason,
      collisions: r.collisions,
      pathLengthM: r.pathLengthM,
      shortestPathM: r.shortestPathM,
      simSeconds: r.simSeconds,
      wallSeconds: r.wallSeconds,
      ateRmseM: r.ateRmseM,
      finalGoalDistanceM: r.finalGoalDistanceM,
    };
  } catch (e) {
    return {
      ...base,
      outcome: 'error',
      reason: (e as Error).message,
      collisions: 0,
      pathLengthM: NaN,
      shortestPathM: null,
      simSeconds: NaN,
      wallSeconds: NaN,
      ateRmseM: NaN,
      finalGoalDistanceM: NaN,
    };
  }
}

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({
    args,
    options: {
      seeds: { type: 'string', default: '20' },
      'first-seed': { type: 'string', default: '1' },
      planners: { type: 'string', default: 'bug,grid' },
      slams: { type: 'string', default: 'seed,grid' },
      scenes: { type: 'string' },
      'max-seconds': { type: 'string', default: '600' },
      // Swept LDS scans: the scene's noise model decides (realistic: on), or forced.
      'motion-distortion': { type: 'string', default: 'scene' },
      jsonl: { type: 'string' },
      from: { type: 'string' },
    },
    strict: true,
  });
  if (values.from) {
    const rows = readFileSync(values.from, 'utf8')
      .split('\n')
      .filter((l) => l.trim())
      .map((l) => JSON.parse(l) as RunRow);
    process.stdout.write(table(rows) + '\n');
    return;
  }
  const seeds = Number(values.seeds);
  const first = Number(values['first-seed']);
  const maxSeconds = Number(values['max-seconds']);
  const md = values['motion-distortion'];
  if (md !== 'scene' && md !== 'on' && md !== 'off') throw new Error(`--motion-distortion: expected scene, on or off, got '${md}'`);
  const distortion = md === 'scene' ? undefined : md === 'on';
  const planners = values.planners!.split(',') as PlannerName[];
  const slams = values.slams!.split(',') as MissionSlamName[];
  const wanted = values.scenes?.split(',');
  const scenes = benchScenes().filter((s) => !wanted || wanted.includes(s.name));
  const rows: RunRow[] = [];
  const t0 = performance.now();
  for (const s of scenes) {
    for (const planner of planners) {
      for (const slam of slams) {
        for (let seed = first; seed < first + seeds; seed++) {
          const row = await runOne(s, planner, slam, seed, maxSeconds, distortion);
          rows.push(row);
          if (values.jsonl) appendFileSync(values.jsonl, JSON.stringify(row) + '\n');
          process.stderr.write(
            `${s.name} ${planner}/${slam} seed ${seed}: ${row.outcome}${success(row) ? '' : ` (${row.reason})`} ${f(row.simSeconds, 1)} s sim, ${f(row.wallSeconds, 1)} s wall\n`,
          );
        }
      }
    }
  }
  process.stdout.write(`planners bench: ${rows.length} runs, motion distortion ${md}, ${((performance.now() - t0) / 1000).toFixed(0)} s wall\n`);
  process.stdout.write(table(rows) + '\n');
}
