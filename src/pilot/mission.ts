/**
 * runMission: one closed-loop mission on a scene, headless: SimRobot + a SLAM + a planner
 * under the Pilot, until an outcome or maxSeconds. Used by `rumbo sim`, the benchmarks
 * and the web app (it has no Node or DOM dependency). The goal is the scene's (WORLD
 * frame), converted to the map frame (the start pose's) for the Pilot.
 */
import type { Planner, SlamEngine, SlamMap } from '../core/contracts.js';
import type { Point2, Pose2 } from '../core/pose.js';
import type { CarmenRecord } from '../io/carmen/types.js';
import type { Scene } from '../scene/types.js';
import { absoluteTrajectoryError } from '../eval/ate.js';
import { createPlanner, type PlannerName } from '../planner/index.js';
import type { FaultCounts, OdometryFaultParams } from '../sim/odometry-faults.js';
import { SimRobot } from '../sim/sim-robot.js';
import { createSlam, SLAM_NAMES, sensorNoiseOptions, type SlamName } from '../slam/index.js';
import type { OutcomeKind, PilotFrame } from './frame.js';
import { Pilot, worldToMap } from './pilot.js';
import { OracleSlam, type OracleSlamOptions } from './oracle-slam.js';
import { compose, inverse } from '../core/pose.js';
import { CarmenRecorder } from './recorder.js';
import { shortestPath } from './shortest.js';

/** A SLAM by name, or 'oracle' = OracleSlam (true pose, map built from scans): the planner with perfect localisation. */
export type MissionSlamName = SlamName | 'oracle';
export const MISSION_SLAM_NAMES: readonly MissionSlamName[] = [...SLAM_NAMES, 'oracle'];

export interface MissionOptions {
  planner: PlannerName | Planner;
  slam: MissionSlamName | SlamEngine;
  /** Noise seed (default the scene's). */
  seed?: number;
  /** Swept LDS scans (default: with the scene's `realistic` LDS noise, see Simulator). */
  motionDistortion?: boolean;
  /** Simulated seconds before `timeout` (default 600: ten minutes). */
  maxSeconds?: number;
  plannerOptions?: Record<string, unknown>;
  slamOptions?: Record<string, unknown>;
  /** Receives the run as CARMEN records (ODOM, ROBOTLASER1, TRUEPOS). */
  log?: (rec: CarmenRecord) => void;
  /** Every frame before an outcome; return true to end the mission (outcome `stopped`). */
  onFrame?: (f: PilotFrame) => boolean | void;
  /**
   * Every frame, the last one (with its outcome) included, with the SLAM's map as it is at
   * this step (exporters such as the MCAP writer read it; call map.grid() only when needed).
   */
  onStep?: (f: PilotFrame, map: SlamMap) => void;
  stopOnCollision?: boolean;
  /** Skip the shortest-path reference (saves a few ms). */
  skipShortest?: boolean;
  /** Faults of real hardware on the robot's reports (SimRobotOptions.faults). */
  faults?: Partial<OdometryFaultParams>;
}

/**
 * The only fields of a MissionResult measured on the wall clock. Everything else replays
 * exactly from the scene and the seed, on any machine, however slow (tests/pilot/replay.test.ts).
 */
export const WALL_CLOCK_FIELDS = ['wallSeconds', 'slamMsMean'] as const;

export interface MissionResult {
  scene: string;
  seed: number;
  planner: string;
  slam: string;
  outcome: OutcomeKind;
  reason: string;
  simSeconds: number;
  wallSeconds: number;
  collisions: number;
  pathLengthM: number;
  /** Shortest collision-free path on the true map with the same inflation [m]; null if none. */
  shortestPathM: number | null;
  finalGoalDistanceM: number;
  ateRmseM: number;
  odometryAteRmseM: number;
  steps: number;
  /** What the hardware faults did (only with `faults`). */
  faultCounts?: FaultCounts;
  safetyInterventions: number;
  /** Mean wall time of a SLAM update [ms] (a measurement: see WALL_CLOCK_FIELDS). */
  slamMsMean: number;
  /** True trajectory in the WORLD frame (x, y per step), for pictures. */
  trueTrajectory: Point2[];
}

function now(): number {
  return typeof performance !== 'undefined' ? performance.now() : Date.now();
}

export async function runMission(scene: Scene, o: MissionOptions): Promise<MissionResult> {
  const t0 = now();
  const seed = o.seed ?? scene.seed;
  const robot = new SimRobot(scene, {
    seed,
    ...(o.motionDistortion !== undefined ? { motionDistortion: o.motionDistortion } : {}),
    ...(o.faults ? { faults: o.faults } : {}),
  });
  const mapFromWorld = inverse(scene.start);
  const slam =
    o.slam === 'oracle'
      ? new OracleSlam(() => compose(mapFromWorld, robot.sim.truePose), mapBounds(scene, mapFromWorld))
      : typeof o.slam === 'string'
        ? createSlam(o.slam, { ...sensorNoiseOptions(o.slam, scene.noise.lidar), ...(o.slamOptions ?? {}) })
        : o.slam;
  const planner = typeof o.planner === 'string' ? createPlanner(o.planner, scene.robot, o.plannerOptions ?? {}) : o.planner;
  const recorder = o.log ? new CarmenRecorder(o.log, scene.robot) : null;
  recorder?.header({ scene: scene.name, seed, planner: planner.name, slam: slam.name });
  const start: Pose2 = scene.start;
  const pilot = new Pilot({
    robot,
    slam,
    planner,
    goal: worldToMap(start, scene.goal),
    worldFromMap: start,
    stopOnCollision: o.stopOnCollision ?? true,
    ...(recorder || o.onStep
      ? {
          onFrame: (f: PilotFrame, raw: { odometryRaw: Pose2; truthWorld?: Pose2 }) => {
            recorder?.frame(f, raw);
            o.onStep?.(f, slam.map);
          },
        }
      : {}),
  });
  const maxSeconds = o.maxSeconds ?? 600;
  const last = await pilot.run(o.onFrame ? (f) => o.onFrame!(f) === true : undefined, { maxSeconds });
  let outcome = last.outcome;
  if (!outcome) {
    pilot.abort('stopped by the caller');
    outcome = pilot.outcome!;
  }
  await robot.close();
  // ATE of the SLAM's own final trajectory when it has one per scan (after loop closure),
  // else of the online estimates.
  const traj = slam.trajectory();
  const est = traj.length === pilot.truths.length ? traj : pilot.estimates;
  const ate = absoluteTrajectoryError(est, pilot.truths);
  const odoAte = absoluteTrajectoryError(pilot.odometries, pilot.truths);
  const sp = o.skipShortest ? null : shortestPath(scene);
  const c = Math.cos(start.theta);
  const s = Math.sin(start.theta);
  const trueTrajectory = pilot.truths.map((p) => ({ x: start.x + c * p.x - s * p.y, y: start.y + s * p.x + c * p.y }));
  return {
    scene: scene.name,
    seed,
    planner: planner.name,
    slam: slam.name,
    outcome: outcome.kind,
    reason: outcome.reason,
    simSeconds: last.time,
    wallSeconds: (now() - t0) / 1000,
    collisions: last.metrics.collisions,
    pathLengthM: last.metrics.pathLengthM,
    shortestPathM: sp && sp.ok ? sp.lengthM : null,
    finalGoalDistanceM: last.metrics.goalDistanceM,
    ateRmseM: ate.rmse,
    odometryAteRmseM: odoAte.rmse,
    steps: last.metrics.steps,
    ...(robot.faultCounts ? { faultCounts: { ...robot.faultCounts } } : {}),
    safetyInterventions: last.metrics.safetyInterventions,
    slamMsMean: last.metrics.slamMsMean,
    trueTrajectory,
  };
}

/** The scene's walls' bounding box in the map frame, plus 1 m, at the SLAM grid's 5 cm cell. */
function mapBounds(scene: Scene, mapFromWorld: Pose2): OracleSlamOptions {
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (const [x1, y1, x2, y2] of scene.walls) {
    for (const [x, y] of [
      [x1, y1],
      [x2, y2],
    ] as const) {
      const p = compose(mapFromWorld, { x, y, theta: 0 });
      minX = Math.min(minX, p.x);
      minY = Math.min(minY, p.y);
      maxX = Math.max(maxX, p.x);
      maxY = Math.max(maxY, p.y);
    }
  }
  return { minX: minX - 1, minY: minY - 1, maxX: maxX + 1, maxY: maxY + 1, resolution: 0.05 };
}
