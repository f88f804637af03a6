/**
 * `rumbo bench planners [--set all|old|narrow] [--seeds 20] [--planners bug,grid] [--slams seed,grid]
 *  [--scenes a,b] [--max-seconds 600] [--motion-distortion scene|on|off] [--jsonl results.jsonl] [--from results.jsonl]`
 *
 * The old set: both planners × both SLAMs over the presets and the generated scenarios, each
 * over N noise seeds; one table row per (scene, planner, slam): success rate (reached, or for
 * the enclosed goal: reported unreachable), runs with a collision, path length / shortest path
 * on the true map (reached runs), mean simulated and wall time, ATE.
 * The narrow set (bench/planners-narrow.ts): the generated narrow scenes, seed k = layout k and
 * noise seed k, GridPlanner only unless --planners says otherwise; its own table.
 * --jsonl appends every run as it finishes (so a long bench can be resumed or tabled later with --from).
 */
import { appendFileSync, readFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { getPreset, PRESET_NAMES } from '../src/scene/presets.js';
import { runMission, type MissionResult, type MissionSlamName } from '../src/pilot/mission.js';
import { defaultMotionDistortion } from '../src/sim/simulator.js';
import type { PlannerName } from '../src/planner/index.js';
import { getScenario, SCENARIO_NAMES } from '../src/scene/scenarios.js';
import { narrowBenchScenes, narrowTable } from './planners-narrow.js';
import { f, failures, groupRows, mean, success, type BenchScene, type RunRow } from './lib/planner-rows.js';

export function benchScenes(): BenchScene[] {
  return [
    ...PRESET_NAMES.map((n) => ({ name: n, scene: getPreset(n)!, reachable: true })),
    ...SCENARIO_NAMES.map((n) => {
      const s = getScenario(n);
      return { name: n, scene: s.scene, reachable: s.reachable };
    }),
  ];
}

export function table(rows: RunRow[]): string {
  const groups = groupRows(rows);
  const out = [
    '| scene | planner | slam | runs | success | collision runs | path / shortest | sim s | wall s | ATE m | failures |',
    '|---|---|---|---|---|---|---|---|---|---|---|',
  ];
  for (const [k, rs] of groups) {
    const [scene, planner, slam] = k.split('|');
    const ok = rs.filter(success);
    const reached = rs.filter((r) => r.outcome === 'reached' && r.shortestPathM);
    const ratio = mean(reached.map((r) => r.pathLengthM / r.shortestPathM!));
    out.push(
      `| ${scene} | ${planner} | ${slam} | ${rs.length} | ${f((100 * ok.length) / rs.length, 0)} % | ${rs.filter((r) => r.collisions > 0).length} | ${f(ratio)} | ${f(mean(rs.map((r) => r.simSeconds)), 1)} | ${f(mean(rs.map((r) => r.wallSeconds)), 2)} | ${f(mean(rs.map((r) => r.ateRmseM)), 3)} | ${failures(rs)} |`,
    );
  }
  return out.join('\n');
}

/** One mission as a table row (a thrown error is a row too, so a long bench keeps going). */
async function runOne(s: BenchScene, planner: PlannerName, slam: MissionSlamName, seed: number, maxSeconds: number, distortion?: boolean): Promise<RunRow> {
  const made = s.sceneFor?.(seed);
  const scene = made?.scene ?? s.scene;
  const base = {
    scene: s.name,
    set: s.set ?? 'old',
    planner,
    slam,
    seed,
    reachable: s.reachable,
    // What the run had: forced, or the scene's noise model's default (realistic: swept).
    motionDistortion: distortion ?? defaultMotionDistortion(scene),
    ...(made ? { passageM: made.passageM } : {}),
  };
  try {
    const r: MissionResult = await runMission(scene, { planner, slam, seed, maxSeconds, ...(distortion !== undefined ? { motionDistortion: distortion } : {}) });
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

/** Both tables of `rows`: the old set's, then the narrow set's. */
function tables(rows: RunRow[]): string {
  const old = rows.filter((r) => (r.set ?? 'old') === 'old');
  const narrow = rows.filter((r) => r.set === 'narrow');
  const out: string[] = [];
  if (old.length) out.push(table(old));
  if (narrow.length) out.push(narrowTable(narrow));
  return out.join('\n\n');
}

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({
    args,
    options: {
      set: { type: 'string', default: 'all' },
      seeds: { type: 'string', default: '20' },
      'first-seed': { type: 'string', default: '1' },
      planners: { type: 'string' },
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
    process.stdout.write(tables(rows) + '\n');
    return;
  }
  const set = values.set!;
  if (!['all', 'old', 'narrow'].includes(set)) throw new Error(`--set must be all, old or narrow, not ${set}`);
  const md = values['motion-distortion']!;
  if (md !== 'scene' && md !== 'on' && md !== 'off') throw new Error(`--motion-distortion: expected scene, on or off, got '${md}'`);
  const distortion = md === 'scene' ? undefined : md === 'on';
  const seeds = Number(values.seeds);
  const first = Number(values['first-seed']);
  const maxSeconds = Number(values['max-seconds']);
  const slams = values.slams!.split(',') as MissionSlamName[];
  const wanted = values.scenes?.split(',');
  const all = [...(set !== 'narrow' ? benchScenes() : []), ...(set !== 'old' ? narrowBenchScenes() : [])];
  const scenes = all.filter((s) => !wanted || wanted.includes(s.name));
  const rows: RunRow[] = [];
  const t0 = performance.now();
  for (const s of scenes) {
    const planners = (values.planners ?? (s.set === 'narrow' ? 'grid' : 'bug,grid')).split(',') as PlannerName[];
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
  process.stdout.write(tables(rows) + '\n');
}
