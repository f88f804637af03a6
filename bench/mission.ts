/**
 * `rumbo bench mission [--scene office] [--seconds 600] [--seed 1] [--slam grid] [--planner grid]`
 *
 * A 10-minute simulated mission, headless: the robot tours the scene's labelled rooms
 * (scene.rooms, then back to the start), one goal after another, with GridSlam and
 * GridPlanner under the Pilot, for `--seconds` of simulated time. Prints the wall time
 * (target ≤ 10 s for 600 s simulated), the split between SLAM and the rest of the loop,
 * goals reached, collisions and ATE.
 */
import { parseArgs } from 'node:util';
import { getPreset } from '../src/scene/presets.js';
import type { Point2 } from '../src/core/pose.js';
import { absoluteTrajectoryError } from '../src/eval/ate.js';
import { Pilot, worldToMap } from '../src/pilot/pilot.js';
import { createPlanner, type PlannerName } from '../src/planner/index.js';
import { SimRobot } from '../src/sim/sim-robot.js';
import { createSlam, type SlamName } from '../src/slam/index.js';

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({
    args,
    options: {
      scene: { type: 'string', default: 'office' },
      seconds: { type: 'string', default: '600' },
      seed: { type: 'string', default: '1' },
      slam: { type: 'string', default: 'grid' },
      planner: { type: 'string', default: 'grid' },
    },
    strict: true,
  });
  const scene = getPreset(values.scene!);
  if (!scene) throw new Error(`unknown preset '${values.scene}'`);
  const seconds = Number(values.seconds);
  const tour: Point2[] = [...(scene.rooms ?? []).map((r) => ({ x: r.x, y: r.y })), { x: scene.start.x, y: scene.start.y }];
  const robot = new SimRobot(scene, { seed: Number(values.seed) });
  const slam = createSlam(values.slam as SlamName);
  const planner = createPlanner(values.planner as PlannerName, scene.robot);
  let k = 0;
  const pilot = new Pilot({ robot, slam, planner, goal: worldToMap(scene.start, tour[0]!), worldFromMap: scene.start, stopOnCollision: false });
  let reached = 0;
  let unreachable = 0;
  let slamMs = 0;
  const t0 = performance.now();
  let simT: number;
  let lastOutcomeStep = -1;
  for (;;) {
    const f = await pilot.step();
    slamMs += f.slam.elapsedMs;
    simT = f.time;
    if (f.outcome && f.step !== lastOutcomeStep) {
      lastOutcomeStep = f.step;
      if (f.outcome.kind === 'reached') reached++;
      else unreachable++;
      process.stderr.write(`${f.time.toFixed(1)} s: goal ${k} ${f.outcome.kind}${f.outcome.kind === 'reached' ? '' : ` (${f.outcome.reason})`}\n`);
      k = (k + 1) % tour.length;
      pilot.setGoal(worldToMap(scene.start, tour[k]!));
    }
    if (simT >= seconds) break;
  }
  const wall = (performance.now() - t0) / 1000;
  const ate = absoluteTrajectoryError(pilot.estimates, pilot.truths);
  const f = pilot.frame!;
  process.stdout.write(
    [
      `mission bench: ${scene.name}, ${values.planner} planner, ${values.slam} SLAM, seed ${values.seed}`,
      `  simulated ${simT.toFixed(0)} s in ${wall.toFixed(2)} s wall (${(simT / wall).toFixed(0)}× real time), ${f.metrics.steps} steps`,
      `  per step: ${((wall * 1000) / f.metrics.steps).toFixed(2)} ms total, SLAM ${(slamMs / f.metrics.steps).toFixed(2)} ms, rest ${((wall * 1000 - slamMs) / f.metrics.steps).toFixed(2)} ms`,
      ...('stats' in planner ? [`  planner: ${JSON.stringify((planner as unknown as { stats: unknown }).stats)}`] : []),
      `  goals reached ${reached}, unreachable/gave up ${unreachable}, collisions ${f.metrics.collisions}, path ${f.metrics.pathLengthM.toFixed(1)} m, ATE ${ate.rmse.toFixed(3)} m`,
    ].join('\n') + '\n',
  );
}
