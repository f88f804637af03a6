// runMission as the CLI, the bench and the UI read it: what it names, measures and returns, on
// short missions (a few simulated seconds) in a small room with scripted planners and SLAMs.
import { describe, expect, it } from 'vitest';
import type { Planner, PlannerInput, PlannerOutput, SlamEngine, SlamMap } from '../../src/core/contracts.js';
import type { Pose2 } from '../../src/core/pose.js';
import type { Odometry, Scan } from '../../src/core/types.js';
import type { CarmenRecord } from '../../src/io/carmen/types.js';
import type { PilotFrame } from '../../src/pilot/frame.js';
import { runMission } from '../../src/pilot/mission.js';
import { makeScene } from '../../src/scene/defaults.js';
import type { Scene } from '../../src/scene/types.js';
import { box } from '../../src/scene/walls.js';

/** Start at (5, 2) facing +y (world), goal 1.2 m ahead: the map frame's x is the world's y. */
const START = { x: 5, y: 2, theta: Math.PI / 2 };
const GOAL = { x: 5, y: 3.2 };

function room(noisy = false, seed = 11): Scene {
  return makeScene({
    name: 'unit-room',
    walls: box(4, 1, 6, 4.5),
    start: START,
    goal: GOAL,
    seed,
    ...(noisy ? {} : { noise: { lidar: { model: 'none' }, odometry: { model: 'none' } } }),
  });
}

/** Drives straight at `speed` m/s until within 5 cm of the goal (map frame), then done. */
class Straight implements Planner {
  readonly name = 'straight';
  constructor(private readonly speed = 0.2) {}
  step(input: PlannerInput): PlannerOutput {
    if (Math.hypot(input.goal.x - input.pose.x, input.goal.y - input.pose.y) < 0.05) return { kind: 'done' };
    return { kind: 'drive', cmd: { left: this.speed, right: this.speed } };
  }
  reset(): void {}
}

/** A SLAM whose online estimates stretch the odometry 1.5× along x, but whose final trajectory is the odometry itself. */
class StretchedOnline implements SlamEngine {
  readonly name = 'stretched';
  readonly map: SlamMap = { lines: () => [], grid: () => ({ resolution: 0.05, originX: -5, originY: -5, width: 200, height: 200, data: new Int8Array(200 * 200) }), version: 1 };
  private readonly poses: Pose2[] = [];
  constructor(private readonly keepTrajectory: boolean) {}
  update(_scan: Scan, odometry: Odometry) {
    this.poses.push({ ...odometry.pose });
    return { pose: this.pose(), map: this.map, info: { corrected: false, elapsedMs: 0 } };
  }
  pose(): Pose2 {
    const p = this.poses[this.poses.length - 1] ?? { x: 0, y: 0, theta: 0 };
    return { x: 1.5 * p.x, y: p.y, theta: p.theta };
  }
  trajectory(): Pose2[] {
    return this.keepTrajectory ? this.poses.map((p) => ({ ...p })) : [];
  }
}

/** Drives an arc (left wheel slower) for `steps` scans, then done. */
class Arc implements Planner {
  readonly name = 'arc';
  private k = 0;
  constructor(private readonly steps: number) {}
  step(): PlannerOutput {
    return this.k++ >= this.steps ? { kind: 'done' } : { kind: 'drive', cmd: { left: 0.1, right: 0.2 } };
  }
  reset(): void {}
}

describe('runMission: what a mission returns', () => {
  it('names the run, and measures the path, the time, the goal distance and the true trajectory in the world frame', async () => {
    const frames: PilotFrame[] = [];
    const r = await runMission(room(), { planner: new Straight(), slam: 'oracle', maxSeconds: 30, onStep: (f) => frames.push(f) });
    expect(r).toMatchObject({ scene: 'unit-room', seed: 11, planner: 'straight', slam: 'oracle', outcome: 'reached', collisions: 0 });
    expect(r.reason).toMatch(/tolerance of the goal/);
    expect(r.steps).toBe(frames.length);
    expect(r.trueTrajectory).toHaveLength(r.steps);
    // Driven north from the start: the world trajectory runs from START up x = 5 to the goal.
    const first = r.trueTrajectory[0]!, last = r.trueTrajectory[r.steps - 1]!;
    expect(Math.hypot(first.x - START.x, first.y - START.y)).toBeLessThan(0.05);
    expect(Math.abs(last.x - 5)).toBeLessThan(0.02);
    expect(Math.abs(last.y - GOAL.y)).toBeLessThan(0.1);
    expect(r.finalGoalDistanceM).toBeCloseTo(Math.hypot(last.x - GOAL.x, last.y - GOAL.y), 2);
    // 1.2 m at 0.2 m/s (plus the ramp up): about 6 s of simulated time, and that far driven.
    expect(r.pathLengthM).toBeGreaterThan(1.1);
    expect(r.pathLengthM).toBeLessThan(1.3);
    expect(r.simSeconds).toBeGreaterThan(5.5);
    expect(r.simSeconds).toBeLessThan(9);
    expect(r.simSeconds).toBeCloseTo(frames[frames.length - 1]!.time, 6);
    // The reference: a straight line in an empty room.
    expect(r.shortestPathM).toBeGreaterThan(1.15);
    expect(r.shortestPathM).toBeLessThan(1.3);
    expect(r.wallSeconds).toBeGreaterThan(0);
    expect(r.faultCounts).toBeUndefined();
    expect(r.safetyInterventions).toBe(0);
  });

  it("scores the SLAM's final trajectory when it has one pose per scan, else its online estimates", async () => {
    const own = await runMission(room(), { planner: new Straight(), slam: new StretchedOnline(true), maxSeconds: 30, skipShortest: true });
    const online = await runMission(room(), { planner: new Straight(), slam: new StretchedOnline(false), maxSeconds: 30, skipShortest: true });
    // Noise-free odometry is the truth: the final trajectory scores zero, the stretched estimates do not.
    expect(own.ateRmseM).toBeLessThan(1e-6);
    expect(own.odometryAteRmseM).toBeLessThan(1e-6);
    expect(online.ateRmseM).toBeGreaterThan(0.05);
    expect(own.shortestPathM).toBeNull();
  });

  it('with noisy odometry, the oracle scores far better than dead reckoning; the seed replays, another seed draws other noise', async () => {
    const a = await runMission(room(true), { planner: new Straight(), slam: 'oracle', maxSeconds: 30, skipShortest: true, seed: 4 });
    const b = await runMission(room(true), { planner: new Straight(), slam: 'oracle', maxSeconds: 30, skipShortest: true, seed: 4 });
    const c = await runMission(room(true), { planner: new Straight(), slam: 'oracle', maxSeconds: 30, skipShortest: true, seed: 5 });
    expect(a.seed).toBe(4);
    expect(b.trueTrajectory).toEqual(a.trueTrajectory);
    expect(b.odometryAteRmseM).toBe(a.odometryAteRmseM);
    // The scripted drive is the same; the odometry's noise is the seed's.
    expect(c.odometryAteRmseM).not.toBe(a.odometryAteRmseM);
    expect(a.ateRmseM).toBeLessThan(0.002);
    expect(a.odometryAteRmseM).toBeGreaterThan(a.ateRmseM);
  });

  it('ends as the caller, the clock or a wall says', async () => {
    let seen = 0;
    const stopped = await runMission(room(), { planner: new Straight(), slam: 'oracle', skipShortest: true, onFrame: () => ++seen >= 5 });
    expect(stopped.outcome).toBe('stopped');
    expect(stopped.reason).toBe('stopped by the caller');
    expect(stopped.steps).toBe(5);
    // A callback that returns nothing (or anything but true) only watches.
    let watched = 0;
    const on = await runMission(room(), { planner: new Straight(), slam: 'oracle', skipShortest: true, maxSeconds: 30, onFrame: () => void watched++ });
    expect(on.outcome).toBe('reached');
    expect(watched).toBe(on.steps - 1); // every frame before the outcome
    const slow = await runMission(room(), { planner: new Straight(0.02), slam: 'oracle', skipShortest: true, maxSeconds: 2 });
    expect(slow.outcome).toBe('timeout');
    expect(slow.simSeconds).toBeLessThan(2.5);
    // Straight at the north wall (the goal beyond it): the safety layer brakes, and says how often.
    const wall = makeScene({ ...room(), goal: { x: 5, y: 6 } });
    const braked = await runMission(wall, { planner: new Straight(), slam: 'oracle', skipShortest: true, maxSeconds: 20 });
    expect(braked.collisions).toBe(0);
    expect(braked.safetyInterventions).toBeGreaterThan(0);
    expect(braked.outcome).not.toBe('reached');
    expect(braked.trueTrajectory[braked.steps - 1]!.y).toBeLessThan(4.5 - 0.15);
  });

  it('logs the run as CARMEN records, a header naming it first, and hands every step the map', async () => {
    const recs: CarmenRecord[] = [];
    const maps: SlamMap[] = [];
    const r = await runMission(room(), { planner: new Straight(), slam: 'oracle', maxSeconds: 30, skipShortest: true, log: (x) => recs.push(x), onStep: (_f, m) => maps.push(m) });
    const params = new Map(recs.filter((x) => x.type === 'PARAM').map((x) => [x.type === 'PARAM' ? x.name : '', x.type === 'PARAM' ? x.value : '']));
    expect(params.get('scene')).toBe('unit-room');
    expect(params.get('seed')).toBe('11');
    expect(params.get('planner')).toBe('straight');
    expect(params.get('slam')).toBe('oracle');
    expect(recs[0]!.type).toBe('PARAM');
    expect(recs.filter((x) => x.type === 'TRUEPOS')).toHaveLength(r.steps);
    expect(maps).toHaveLength(r.steps);
    // The oracle's map covers the walls, a metre round them, in the map frame (x along the world's y).
    const g = maps[maps.length - 1]!.grid();
    expect(g.originX).toBeLessThanOrEqual(-1 - 1 + 1e-9); // walls from y 1 (1 m behind the start) − 1 m
    expect(g.originX + g.width * g.resolution).toBeGreaterThanOrEqual(2.5 + 1 - 0.05); // to y 4.5 (2.5 m ahead) + 1 m
    expect(g.originY).toBeLessThanOrEqual(-1 - 1 + 1e-9); // x 6 is 1 m to the right
  });

  it('counts the hardware faults it was asked to simulate', async () => {
    const r = await runMission(room(true), { planner: new Straight(), slam: 'oracle', maxSeconds: 30, skipShortest: true, faults: { stallRate: 0.5, stallMinScans: 1, stallMaxScans: 2 } });
    expect(r.faultCounts).toBeDefined();
    expect(Object.values(r.faultCounts!).some((v) => v > 0)).toBe(true);
  });

  it('the true trajectory is each frame\'s true pose carried into the world frame, from a turned start', async () => {
    const scene = makeScene({ ...room(), start: { x: 4.6, y: 1.5, theta: 0.7 }, goal: { x: 5.5, y: 4 } });
    const frames: PilotFrame[] = [];
    const r = await runMission(scene, { planner: new Arc(25), slam: 'oracle', maxSeconds: 30, skipShortest: true, onStep: (f) => frames.push(f) });
    expect(r.outcome).toBe('reached');
    const c = Math.cos(0.7), s = Math.sin(0.7);
    let turned = 0;
    frames.forEach((f, k) => {
      const t = f.truth!;
      turned = Math.max(turned, Math.abs(t.y));
      expect(r.trueTrajectory[k]!.x).toBeCloseTo(4.6 + c * t.x - s * t.y, 9);
      expect(r.trueTrajectory[k]!.y).toBeCloseTo(1.5 + s * t.x + c * t.y, 9);
    });
    expect(turned).toBeGreaterThan(0.05); // the arc left the start's x axis, so both terms count
  });

  it('measures its wall-clock time in seconds', async () => {
    const t0 = performance.now();
    const r = await runMission(room(), { planner: new Straight(), slam: 'oracle', maxSeconds: 30, skipShortest: true });
    const elapsed = (performance.now() - t0) / 1000;
    expect(r.wallSeconds).toBeGreaterThan(0);
    expect(r.wallSeconds).toBeLessThanOrEqual(elapsed);
  });

  it("the oracle's map is the walls' box in the map frame and a metre round it", async () => {
    const maps: SlamMap[] = [];
    await runMission(room(), { planner: new Arc(2), slam: 'oracle', maxSeconds: 5, skipShortest: true, onStep: (_f, m) => maps.push(m) });
    const g = maps[0]!.grid();
    // Walls x 4–6, y 1–4.5 (world); from START facing +y: map x = world y − 2 in [−1, 2.5], map y = 5 − world x in [−1, 1].
    const box = { minX: g.originX, minY: g.originY, maxX: g.originX + g.width * g.resolution, maxY: g.originY + g.height * g.resolution };
    expect(box.minX).toBeCloseTo(-2, 1);
    expect(box.maxX).toBeCloseTo(3.5, 1);
    expect(box.minY).toBeCloseTo(-2, 1);
    expect(box.maxY).toBeCloseTo(2, 1);
    expect(g.resolution).toBe(0.05);
  });

  it('hands the SLAM and the planner named their options, and the simulator its motion distortion', async () => {
    const maps: SlamMap[] = [];
    await runMission(room(), { planner: 'bug', slam: 'grid', slamOptions: { resolution: 0.1 }, maxSeconds: 2, skipShortest: true, onStep: (_f, m) => maps.push(m) });
    expect(maps[maps.length - 1]!.grid().resolution).toBeCloseTo(0.1, 9);
    const fast = await runMission(room(), { planner: 'bug', slam: 'oracle', maxSeconds: 30, skipShortest: true });
    const slow = await runMission(room(), { planner: 'bug', slam: 'oracle', plannerOptions: { speed: 0.08 }, maxSeconds: 60, skipShortest: true });
    expect(fast.outcome).toBe('reached');
    expect(slow.outcome).toBe('reached');
    expect(slow.simSeconds).toBeGreaterThan(1.5 * fast.simSeconds);
    // Turning on the spot: a swept scan differs from an instantaneous one; this scene's default is instantaneous.
    const spin: Planner = { name: 'spin', step: () => ({ kind: 'drive', cmd: { left: -0.15, right: 0.15 } }), reset: () => {} };
    const scans = async (motionDistortion?: boolean): Promise<Float32Array> => {
      const frames: PilotFrame[] = [];
      await runMission(room(), { planner: spin, slam: 'oracle', maxSeconds: 2, skipShortest: true, ...(motionDistortion === undefined ? {} : { motionDistortion }), onStep: (f) => frames.push(f) });
      return frames[6]!.scan.ranges;
    };
    const [swept, still, byDefault] = [await scans(true), await scans(false), await scans()];
    expect([...swept]).not.toEqual([...still]);
    expect([...byDefault]).toEqual([...still]);
  });
});
