/**
 * `rumbo bench thesis-paths [--out /tmp/paths] [--slam grid] [--seed 1]`
 *
 * The thesis's two planner scenarios on the seed-floor preset (ch. 7, figures 37 and 38):
 * room 2 → room 1 and room 3 → room 1. Runs the BugPlanner (the thesis's algorithm) and
 * the GridPlanner on each and writes PNG pictures of the true paths (bug orange, grid
 * blue; one picture per planner and one with both), and prints their figures.
 */
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { getPreset } from '../src/scene/presets.js';
import type { Scene } from '../src/scene/types.js';
import { runMission, type MissionResult, type MissionSlamName } from '../src/pilot/mission.js';
import { renderRun } from './lib/render-png.js';

/** seed-floor with the start in room `from` and the goal in room `to` (room centres from scene.rooms). */
export function thesisScenario(from: string, to: string): Scene {
  const base = getPreset('seed-floor')!;
  const room = (n: string): { x: number; y: number } => {
    const r = base.rooms?.find((q) => q.name === n);
    if (!r) throw new Error(`seed-floor has no room '${n}'`);
    return r;
  };
  const a = room(from);
  const b = room(to);
  return { ...base, name: `seed-floor room ${from} → room ${to}`, start: { x: a.x, y: a.y, theta: 0 }, goal: { x: b.x, y: b.y } };
}

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({
    args,
    options: {
      out: { type: 'string', default: '/tmp/paths' },
      slam: { type: 'string', default: 'grid' },
      seed: { type: 'string', default: '1' },
      'max-seconds': { type: 'string', default: '600' },
    },
    strict: true,
  });
  const out = values.out!;
  mkdirSync(out, { recursive: true });
  const slam = values.slam as MissionSlamName;
  const seed = Number(values.seed);
  const lines: string[] = ['| mission | planner | outcome | path m | shortest m | ratio | sim s | collisions |', '|---|---|---|---|---|---|---|---|'];
  for (const [from, to] of [
    ['2', '1'],
    ['3', '1'],
  ] as const) {
    const scene = thesisScenario(from, to);
    const results: Record<string, MissionResult> = {};
    for (const planner of ['bug', 'grid'] as const) {
      const r = await runMission(scene, { planner, slam, seed, maxSeconds: Number(values['max-seconds']) });
      results[planner] = r;
      renderRun(scene, [{ points: r.trueTrajectory, rgb: planner === 'bug' ? [235, 120, 20] : [30, 90, 220] }], join(out, `room${from}-room${to}-${planner}.png`));
      const ratio = r.shortestPathM ? r.pathLengthM / r.shortestPathM : NaN;
      lines.push(
        `| room ${from} → room ${to} | ${planner} | ${r.outcome} | ${r.pathLengthM.toFixed(2)} | ${r.shortestPathM?.toFixed(2) ?? '–'} | ${ratio.toFixed(2)} | ${r.simSeconds.toFixed(1)} | ${r.collisions} |`,
      );
    }
    renderRun(
      scene,
      [
        { points: results.bug!.trueTrajectory, rgb: [235, 120, 20] },
        { points: results.grid!.trueTrajectory, rgb: [30, 90, 220] },
      ],
      join(out, `room${from}-room${to}-both.png`),
    );
  }
  process.stdout.write(`thesis paths (slam ${slam}, seed ${seed}); pictures in ${out}\n${lines.join('\n')}\n`);
}
