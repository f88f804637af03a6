/** The Pilot step by step with a scripted robot, SLAM and planners: the wheel command, the frame the UI shows, the
 * outcome, and the map ↔ world transforms. No simulator missions. */
import { describe, expect, it } from 'vitest';
import type { Planner, PlannerInput, PlannerOutput, Robot, RobotGone, RobotSample, SlamEngine, SlamMap, SlamUpdate } from '../../src/core/contracts.js';
import { deskewScan } from '../../src/core/deskew.js';
import { DEFAULT_ROBOT, type RobotParams } from '../../src/core/params.js';
import type { Pose2 } from '../../src/core/pose.js';
import type { DriveCommand, Odometry, Scan } from '../../src/core/types.js';
import type { PilotFrame } from '../../src/pilot/frame.js';
import { mapToWorld, Pilot, worldToMap, type PilotOptions } from '../../src/pilot/pilot.js';
import { FakeRobot, OdometryMapper, rect } from './doubles.js';

const ZERO = { left: 0, right: 0 };
const A = DEFAULT_ROBOT.maxWheelAccel; // 0.5 m/s²
const ORIGIN: Pose2 = { x: 0, y: 0, theta: 0 };

/** One tick of the script: stamp (default k · 0.25 s), odometry, truth, returns [beam, range], swept or gone. */
type Tick = { stamp?: number; odo?: Pose2; truth?: Pose2; collisions?: number; returns?: [number, number][]; swept?: boolean; gone?: string };

/** A robot that plays a script, one tick a scan, and records every drive and stop. */
class ScriptRobot implements Robot {
  readonly params: RobotParams;
  readonly log: (DriveCommand | 'stop')[] = [];
  lastScan: Scan | null = null;
  private k = 0;
  constructor(private readonly tick: (k: number) => Tick = () => ({}), params: Partial<RobotParams> = {}) { this.params = { ...DEFAULT_ROBOT, ...params }; }
  next(): Promise<RobotSample | RobotGone> {
    const t = this.tick(this.k);
    const stamp = t.stamp ?? this.k * 0.25;
    this.k++;
    if (t.gone) return Promise.resolve({ kind: 'disconnected', reason: t.gone });
    const ranges = new Float32Array(360).fill(NaN);
    for (const [i, r] of t.returns ?? []) ranges[i] = r;
    const scan: Scan = { stamp, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges };
    if (t.swept) Object.assign(scan, { timeIncrement: 0.2 / 360, scanTime: 0.2 });
    this.lastScan = scan;
    const s: RobotSample = { kind: 'scan', scan, odometry: { stamp, pose: t.odo ?? ORIGIN } };
    if (t.truth) s.truth = { pose: t.truth, collisions: t.collisions ?? 0 };
    return Promise.resolve(s);
  }
  drive(cmd: DriveCommand): void { this.log.push({ ...cmd }); }
  stop(): void { this.log.push('stop'); }
  close(): Promise<void> { return Promise.resolve(); }
}

type SlamTick = { pose?: Pose2; corrected?: boolean; elapsedMs?: number; note?: string; warning?: string };
/** A SLAM that answers the odometry pose (or the script's), with the script's diagnostics. */
class ScriptSlam implements SlamEngine {
  readonly name = 'script-slam';
  updates = 0;
  private p: Pose2 = ORIGIN;
  readonly map: SlamMap;
  constructor(private readonly tick: (k: number) => SlamTick = () => ({})) {
    const grid = { resolution: 0.05, originX: 0, originY: 0, width: 1, height: 1, data: new Int8Array(1) };
    const version = (): number => 10 * this.updates;
    this.map = { lines: () => [], grid: () => grid, get version() { return version(); } };
  }
  update(_scan: Scan, odometry: Odometry): SlamUpdate {
    const t = this.tick(this.updates++);
    this.p = { ...(t.pose ?? odometry.pose) };
    const info = { corrected: t.corrected ?? false, elapsedMs: t.elapsedMs ?? 0, ...(t.note ? { note: t.note } : {}), ...(t.warning ? { warning: t.warning } : {}) };
    return { pose: { ...this.p }, map: this.map, info };
  }
  pose(): Pose2 { return { ...this.p }; }
  trajectory(): Pose2[] { return []; }
}

/** A planner that answers the script's output for its k-th call, and counts resets. */
class ScriptPlanner implements Planner {
  readonly name = 'script-planner';
  readonly inputs: PlannerInput[] = [];
  resets = 0;
  constructor(private readonly out: (k: number) => PlannerOutput) {}
  step(i: PlannerInput): PlannerOutput { return this.out(this.inputs.push(i) - 1); }
  reset(): void { this.resets++; }
}

const drive = (left: number, right = left): PlannerOutput => ({ kind: 'drive', cmd: { left, right } });
const near = (got: number[], want: number[]) => want.forEach((w, i) => expect(got[i]).toBeCloseTo(w, 9));
const xyt = (p: Pose2 | undefined) => [p!.x, p!.y, p!.theta];
const sent = (r: ScriptRobot): DriveCommand[] => r.log.filter((c): c is DriveCommand => c !== 'stop');

const steps = async (pilot: Pilot, n: number): Promise<PilotFrame[]> => { const out = []; for (let k = 0; k < n; k++) out.push(await pilot.step()); return out; };
/** A pilot on the script robot and SLAM, goal 5 m ahead, stuck detection off unless asked. */
const pilotWith = (o: Partial<PilotOptions>): Pilot => new Pilot({ robot: new ScriptRobot(), slam: new ScriptSlam(), goal: { x: 5, y: 0 }, stuck: false, ...o });

describe('Pilot: the wheel command', () => {
  it('ramps by maxWheelAccel × the time between scans (one scan period on the first), up and down', async () => {
    const robot = new ScriptRobot();
    const f = await steps(pilotWith({ robot, planner: new ScriptPlanner((k) => drive(k < 4 ? 0.3 : 0)) }), 7);
    const want = [A * 0.2, A * 0.2 + A * 0.25, 0.3, 0.3, 0.3 - A * 0.25, 0.3 - 2 * A * 0.25, 0];
    near(f.map((fr) => fr.command.left), want);
    expect(sent(robot).map((c) => c.right)).toEqual(f.map((fr) => fr.command.right));
    expect([f.map((fr) => fr.time), f[0]!.requested]).toEqual([[0, 0.25, 0.5, 0.75, 1, 1.25, 1.5], { left: 0.3, right: 0.3 }]);
  });

  it('measures the time from the scan stamps: a late scan ramps further, one that goes back a scan period', async () => {
    const stamps = [10, 10.5, 10.375, 10.625];
    const f = await steps(pilotWith({ robot: new ScriptRobot((k) => ({ stamp: stamps[k] })), planner: new ScriptPlanner(() => drive(0.6)) }), 4);
    const want = [A * 0.2, A * 0.2 + A * 0.5, A * 0.2 + A * 0.5 + A * 0.2, A * 0.2 + A * 0.5 + A * 0.2 + A * 0.25];
    near(f.map((fr) => fr.command.left), want);
    expect(f.map((fr) => fr.time)).toEqual([0, 0.5, 0.375, 0.625]);
  });

  it('stops the wheels when the planner is done, with the time in the reason, and asks it no more', async () => {
    const robot = new ScriptRobot();
    const planner = new ScriptPlanner((k) => (k < 2 ? drive(0.2) : { kind: 'done' }));
    const pilot = pilotWith({ robot, planner });
    const f = await steps(pilot, 4);
    expect(f[2]!.outcome).toEqual({ kind: 'reached', reason: "within the planner's tolerance of the goal after 0.5 s" });
    expect([f[2]!.command, f[3]!.command, f[3]!.note]).toEqual([ZERO, ZERO, 'finished: reached']);
    expect([sent(robot).length, robot.log[2], planner.inputs.length, pilot.outcome?.kind]).toEqual([2, 'stop', 3, 'reached']);
    // 'unreachable' too, with the planner's reason; the first outcome stays.
    const r2 = new ScriptRobot();
    const p2 = pilotWith({ robot: r2, planner: new ScriptPlanner((k) => (k < 1 ? drive(0.2) : { kind: 'unreachable', why: 'no path: walled in' })) });
    const g = await steps(p2, 2);
    expect([g[1]!.outcome, g[1]!.command, r2.log[1]]).toEqual([{ kind: 'unreachable', reason: 'no path: walled in' }, ZERO, 'stop']);
    p2.abort();
    expect(p2.outcome?.kind).toBe('unreachable');
  });

  it('abort stops the wheels at once; a new goal then ramps up from standstill', async () => {
    const robot = new ScriptRobot();
    const planner = new ScriptPlanner(() => drive(0.3));
    const pilot = pilotWith({ robot, planner });
    await steps(pilot, 3);
    expect(sent(robot)[2]).toEqual({ left: 0.3, right: 0.3 });
    pilot.abort();
    expect([robot.log[3], pilot.outcome]).toEqual(['stop', { kind: 'stopped', reason: 'stopped by the user' }]);
    pilot.setGoal({ x: 6, y: 0 });
    expect([pilot.outcome, planner.resets]).toEqual([null, 1]);
    const f = await pilot.step();
    expect([f.command.left, f.outcome]).toEqual([A * 0.25, undefined]);
    pilot.abort('the user pressed stop');
    const g = await pilot.step();
    expect([g.outcome, g.note, g.command, robot.log.slice(5)]).toEqual([{ kind: 'stopped', reason: 'the user pressed stop' }, 'finished: stopped', ZERO, ['stop', 'stop']]);
  });
});

describe('Pilot: goal, mode and teleop', () => {
  it('holds still without a goal or a planner, saying why; setGoal copies the goal, null clears it, the wheels ramp down', async () => {
    const planner = new ScriptPlanner(() => drive(0.3));
    const n = await pilotWith({ planner, goal: undefined }).step();
    expect([n.note, n.goal, n.command, planner.inputs.length]).toEqual(['no goal set', null, ZERO, 0]);
    const np = await pilotWith({}).step();
    expect([np.note, np.requested]).toEqual(['no planner', ZERO]);
    const pilot = pilotWith({ planner, goal: null });
    const goal = { x: 2, y: -1 };
    pilot.setGoal(goal);
    goal.x = 99;
    const f = await steps(pilot, 3);
    expect([f[2]!.goal, planner.inputs[0]!.goal]).toEqual([{ x: 2, y: -1 }, { x: 2, y: -1 }]);
    pilot.setGoal(null);
    const g = await pilot.step();
    expect([g.note, g.goal, g.command.left]).toEqual(['no goal set', null, 0.3 - A * 0.25]);
  });

  it('teleop without a planner drives the user command (a copy), ramped; no outcome', async () => {
    const robot = new FakeRobot(rect(-5, -5, 5, 5), { x: 0, y: 0, theta: 0 });
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), mode: 'teleop' });
    const cmd = { left: 0.2, right: 0.2 };
    pilot.teleop(cmd);
    cmd.left = -1;
    const f = await steps(pilot, 4);
    expect([f.map((x) => x.mode), robot.commands.map((c) => c.left)]).toEqual([['teleop', 'teleop', 'teleop', 'teleop'], [0.1, 0.2, 0.2, 0.2]]);
    expect([f[3]!.requested, f[3]!.note, pilot.outcome]).toEqual([{ left: 0.2, right: 0.2 }, undefined, null]);
    expect(robot.pose.x).toBeGreaterThan(0.05);
    pilot.setMode('auto'); // no planner to reset
    pilot.setGoal({ x: 1, y: 0 });
    expect((await pilot.step()).note).toBe('no planner');
  });

  it('setMode to the same mode keeps the teleop command; a switch drops it and resets the planner', async () => {
    const planner = new ScriptPlanner(() => drive(0.3));
    const pilot = pilotWith({ planner, mode: 'teleop' });
    pilot.teleop({ left: -0.1, right: 0.1 });
    pilot.setMode('teleop');
    expect([(await pilot.step()).requested, planner.resets]).toEqual([{ left: -0.1, right: 0.1 }, 0]);
    pilot.setMode('auto');
    const a = await pilot.step();
    expect([a.mode, a.requested, planner.resets]).toEqual(['auto', { left: 0.3, right: 0.3 }, 1]);
    pilot.setMode('teleop');
    const t = await pilot.step();
    expect([t.requested, planner.resets]).toEqual([ZERO, 2]);
    // An outcome survives a switch to teleop and is cleared by the switch back to auto.
    pilot.setMode('auto');
    await pilot.step();
    pilot.abort();
    pilot.setMode('teleop');
    expect(pilot.outcome?.kind).toBe('stopped');
    pilot.setMode('auto');
    expect(pilot.outcome).toBeNull();
    expect((await pilot.step()).outcome).toBeUndefined();
  });
});

describe('Pilot: collisions and a robot that goes away', () => {
  const start: Pose2 = { x: 2, y: 1, theta: Math.PI / 2 };
  const world = (k: number): Pose2 => ({ x: 2 + 0.25 * k, y: 1 - k, theta: 0 });

  it('ends the mission at the first contact, the place in world coordinates, wheels stopped', async () => {
    const robot = new ScriptRobot((k) => ({ truth: world(k), collisions: k < 2 ? 3 : 4 }));
    const f = await steps(pilotWith({ robot, planner: new ScriptPlanner(() => drive(0.3)), worldFromMap: start }), 3);
    expect(f[1]!.outcome).toBeUndefined(); // contacts before the mission are not its own
    expect(f[2]!.outcome).toEqual({ kind: 'collision', reason: 'touched a wall at (2.50, -1.00) (world frame) after 0.5 s' });
    expect([f[2]!.command, f[2]!.requested, robot.log[2], f[2]!.worldFromMap]).toEqual([ZERO, ZERO, 'stop', start]);
    // World (2.5, -1) seen from (2, 1) facing +y: 2 m behind-right → map (−2, −0.5), heading −90°.
    near(xyt(f[2]!.truth), [-2, -0.5, -Math.PI / 2]);
  });

  it('keeps going after a contact with stopOnCollision false, and in teleop', async () => {
    for (const o of [{ stopOnCollision: false }, { mode: 'teleop' as const }]) {
      const robot = new ScriptRobot((k) => ({ truth: world(k), collisions: k < 1 ? 0 : 1 }));
      const pilot = pilotWith({ robot, planner: new ScriptPlanner(() => drive(0.3)), ...o });
      pilot.teleop({ left: 0.3, right: 0.3 });
      const f = await steps(pilot, 3);
      expect([f[2]!.outcome, f[2]!.metrics.collisions, f[2]!.command.left > 0.2]).toEqual([undefined, 1, true]);
    }
  });

  it('a contact in a real box: reason at the robot’s true world position, with a rotated start', async () => {
    const robot = new FakeRobot(rect(0, 0, 2, 2), { x: 1, y: 1, theta: Math.PI / 2 });
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), planner: new ScriptPlanner(() => drive(0.3)), goal: { x: 5, y: 0 }, safety: false });
    const f = await pilot.run(undefined, { maxSeconds: 10 });
    expect(f.outcome?.kind).toBe('collision');
    expect(f.outcome?.reason).toContain(`(${robot.pose.x.toFixed(2)}, ${robot.pose.y.toFixed(2)}) (world frame)`);
    expect(robot.pose.y).toBeGreaterThan(1.8);
    // Map frame: the start pose is the origin, facing +x: the robot went forward along x.
    near(xyt(f.truth), [robot.pose.y - 1, 1 - robot.pose.x]);
  });

  it('a robot gone before the first scan is an error naming the reason; later, it ends the mission', async () => {
    await expect(pilotWith({ robot: new ScriptRobot(() => ({ gone: 'cable pulled' })) }).step()).rejects.toThrow('robot gone before the first scan: cable pulled');
    // Gone later: the mission ends on the last frame, wheels stopped.
    const robot = new ScriptRobot((k) => (k < 2 ? {} : { gone: 'port closed' }));
    const pilot = pilotWith({ robot, planner: new ScriptPlanner(() => drive(0.3)) });
    const f = await steps(pilot, 3);
    expect(f[2]!.outcome).toEqual({ kind: 'disconnected', reason: 'robot gone: port closed' });
    expect([f[2]!.command, f[2]!.step, f[2]!.requested, robot.log[2]]).toEqual([ZERO, 2, f[1]!.requested, 'stop']);
    expect([f[1]!.command.left > 0, pilot.frame, pilot.outcome?.kind]).toEqual([true, f[2], 'disconnected']);
  });
});

describe('Pilot: what a frame shows', () => {
  const odo = [{ x: 1, y: 2, theta: Math.PI / 2 }, { x: 1, y: 2.5, theta: Math.PI / 2 }];
  const truth = [{ x: 3, y: 4, theta: 0 }, { x: 3.5, y: 4, theta: 0 }];
  const slamTicks: SlamTick[] = [{ pose: { x: 0.1, y: 0.2, theta: 0.3 } }, { pose: { x: 0.4, y: 0.1, theta: 0 }, corrected: true, elapsedMs: 7, note: 'matched', warning: 'jump' }];
  const est = slamTicks.map((t) => t.pose);

  it('poses in the map frame, the scan (a copy), the SLAM, the plan and the counts', async () => {
    const robot = new ScriptRobot((k) => ({ stamp: 100 + 0.25 * k, odo: odo[k], truth: truth[k], swept: k === 1, returns: [[90, 2]] }));
    const path = [{ x: 0, y: 0 }, { x: 2, y: 1 }];
    const planner = new ScriptPlanner((k) => ({ kind: 'drive', cmd: { left: 0.1, right: 0.2 }, ...(k === 1 ? { path, note: 'following' } : {}) }));
    const seen: { f: PilotFrame; raw: Pose2; world?: Pose2 }[] = [];
    const onFrame: PilotOptions['onFrame'] = (f, s) => seen.push({ f, raw: s.odometryRaw, world: s.truthWorld });
    const pilot = new Pilot({ robot, slam: new ScriptSlam((k) => slamTicks[k]!), planner, goal: { x: 5, y: 0 }, onFrame });
    const [a, b] = (await steps(pilot, 2)) as [PilotFrame, PilotFrame];
    robot.lastScan!.ranges[90] = 9;
    path[1]!.x = 9;
    expect([a.step, b.step, b.time, b.mode, a.pose, b.pose, b.goal]).toEqual([1, 2, 0.25, 'auto', est[0], est[1], { x: 5, y: 0 }]);
    // Odometry relative to its first reading: 0.5 m along the first heading is +x.
    near(xyt(b.odometry), [0.5, 0, 0]);
    expect([a.truth, b.truth, b.worldFromMap]).toEqual([ORIGIN, { x: 0.5, y: 0, theta: 0 }, truth[0]]);
    expect([b.scan.ranges[90], b.scan.stamp, b.scan.timeIncrement, b.scan.scanTime]).toEqual([2, 100.25, 0.2 / 360, 0.2]);
    expect([['timeIncrement', 'scanTime'].filter((k) => k in a.scan), ['deskew', 'path', 'note'].filter((k) => k in a), 'safety' in b]).toEqual([[], [], false]);
    expect(a.slam).toStrictEqual({ name: 'script-slam', corrected: false, elapsedMs: 0, mapVersion: 10 });
    expect(b.slam).toEqual({ name: 'script-slam', corrected: true, elapsedMs: 7, mapVersion: 20, note: 'matched', warning: 'jump' });
    expect([b.path, b.note, b.metrics.steps]).toEqual([[{ x: 0, y: 0 }, { x: 2, y: 1 }], 'following', 2]);
    expect([pilot.frame, pilot.estimates, pilot.truths, pilot.odometries[0], pilot.stamps]).toEqual([b, est, [a.truth, b.truth], ORIGIN, [100, 100.25]]);
    expect(seen).toEqual([{ f: a, raw: odo[0], world: truth[0] }, { f: b, raw: odo[1], world: truth[1] }]);
  });

  it('what the planner is given: the SLAM pose and map, the scan, the goal and the mission time', async () => {
    const robot = new ScriptRobot((k) => ({ stamp: 3 + 0.25 * k, returns: [[0, 1.5]] }));
    const slam = new ScriptSlam((k) => ({ pose: { x: k, y: 0, theta: 0 } }));
    const planner = new ScriptPlanner(() => drive(0.1));
    await steps(pilotWith({ robot, slam, planner, goal: { x: 4, y: 1 } }), 2);
    const i = planner.inputs[1]!;
    expect([i.pose, i.goal, i.time]).toEqual([{ x: 1, y: 0, theta: 0 }, { x: 4, y: 1 }, 0.25]);
    expect([i.map, i.scan.ranges[0]]).toEqual([slam.map, Math.fround(1.5)]);
  });

  it('without truth: no truth and no worldFromMap unless given (then a copy of it); onFrame gets no truth', async () => {
    const worlds: (Pose2 | undefined)[] = [];
    const f = await pilotWith({ planner: new ScriptPlanner(() => drive(0.1)), onFrame: (_f, s) => worlds.push(s.truthWorld) }).step();
    expect([['truth', 'worldFromMap', 'deskew', 'safety', 'path', 'note', 'outcome'].filter((k) => k in f), worlds]).toEqual([[], [undefined]]);
    const w = { x: 1, y: 2, theta: 3 };
    const p = pilotWith({ worldFromMap: w });
    w.x = 7;
    expect((await p.step()).worldFromMap).toEqual({ x: 1, y: 2, theta: 3 });
    expect(p.truths).toEqual([]);
  });
});

describe('Pilot: safety layer, stuck detection, deskewing', () => {
  const r = DEFAULT_ROBOT.bodyRadius + 0.03; // the default safety margin
  const reckless = (o: Partial<PilotOptions> = {}) => pilotWith({ planner: new ScriptPlanner(() => drive(0.3)), ...o });

  it('slows what cannot stop in time before a return, says so with the free distance; options and off switch count', async () => {
    // 0.2 m ahead leaves 0.02 m: from the first ramp step (0.1 m/s) the wheels cannot stop in it.
    const robot = new ScriptRobot(() => ({ returns: [[0, 0.2]] }));
    const f = await reckless({ robot }).step();
    expect([f.safety, f.requested, f.metrics.safetyInterventions]).toEqual([`slowed (free ${(0.2 - r).toFixed(2)} m)`, { left: 0.3, right: 0.3 }, 1]);
    expect([f.command.left > 0, f.command.left < A * 0.2, sent(robot)[0]]).toEqual([true, true, f.command]);
    const off = await reckless({ robot: new ScriptRobot(() => ({ returns: [[0, 0.2]] })), safety: false }).step();
    expect([off.safety, off.command.left]).toEqual([undefined, A * 0.2]);
    // 0.27 m ahead is far enough with the default margin, not with a 0.1 m one.
    const at = (o: Partial<PilotOptions>) => reckless({ robot: new ScriptRobot(() => ({ returns: [[0, 0.27]] })), ...o }).step();
    expect([(await at({})).safety, (await at({ safety: { margin: 0.1 } })).safety]).toEqual([undefined, `slowed (free ${(0.27 - 0.25).toFixed(2)} m)`]);
  });

  // Scan 1 at the origin sees one return, scan 2 nothing after the robot moved by `to`: remembered ahead, or forgotten.
  it.each([
    ['0.17 m forward: remembered', [0, 0.37], { x: 0.17, y: 0, theta: 0 }, {}, true],
    ['0.17 m forward, no memory', [0, 0.37], { x: 0.17, y: 0, theta: 0 }, { memoryScans: 0 }, false],
    ['a 0.5 m jump no robot drives in a scan: forgotten', [0, 0.7], { x: 0.5, y: 0, theta: 0 }, {}, false],
    ['a 1.5 rad turn: remembered', [86, 0.2], { x: 0, y: 0, theta: 1.5 }, {}, true],
    ['a 1.7 rad jump: forgotten', [97, 0.2], { x: 0, y: 0, theta: 1.7 }, {}, false],
  ] as const)('the safety layer remembers the last scans: %s', async (_, ret, to, safety, kept) => {
    const robot = new ScriptRobot((k) => (k === 0 ? { returns: [[...ret]] } : { odo: to }));
    const f = await steps(reckless({ robot, safety }), 2);
    expect([f[0]!.safety, f[1]!.safety !== undefined]).toEqual([undefined, kept]);
  });

  it('replans when nothing moves while the planner asks to, then gives up with the wheels stopped', async () => {
    const robot = new ScriptRobot();
    const planner = new ScriptPlanner(() => ({ kind: 'drive', cmd: { left: 0.2, right: 0.2 }, note: 'going' }));
    const pilot = pilotWith({ robot, planner, stuck: { window: 0.5, maxRecoveries: 1 } });
    const f = await steps(pilot, 5);
    expect(f.slice(0, 4).map((x) => x.note)).toEqual(['going', 'going', 'stuck: replanning (1)', 'going']);
    expect([planner.resets, f[3]!.metrics.stuckReplans, f[3]!.outcome]).toEqual([1, 1, undefined]);
    expect([f[4]!.outcome?.kind, f[4]!.command, robot.log[4]]).toEqual(['unreachable', ZERO, 'stop']);
    expect(f[4]!.outcome?.reason).toMatch(/^stuck: no progress at \(0\.00, 0\.00\) for 0\.5 s/);
  });

  it('a new goal or a mode switch starts stuck detection afresh; none with stuck off or in teleop', async () => {
    for (const reset of [(p: Pilot) => p.setGoal({ x: 5, y: 0 }), (p: Pilot) => (p.setMode('teleop'), p.setMode('auto'))]) {
      const pilot = reckless({ stuck: { window: 0.5, maxRecoveries: 1 } });
      await steps(pilot, 3);
      reset(pilot);
      const f = await steps(pilot, 3);
      expect([f[2]!.note, f[2]!.outcome]).toEqual(['stuck: replanning (1)', undefined]);
    }
    // Off: not even after the default 10 s window; teleop: never.
    for (const o of [{ stuck: false as const }, { mode: 'teleop' as const, stuck: { window: 0.5, maxRecoveries: 0 } }]) {
      const pilot = reckless(o);
      pilot.teleop({ left: 0.2, right: 0.2 });
      expect((await steps(pilot, 42)).filter((x) => x.outcome || x.note)).toEqual([]);
    }
  });

  // A 0.25 m wheel base: 0.0125 m/s on one wheel is exactly 0.05 rad/s.
  it.each([
    [0.2, 0.2, true], [-0.2, -0.2, true], [0.1, -0.1, true], [-0.1, 0.1, true],
    [0.01, 0.01, false], [-0.01, -0.01, false], [0, 0.0125, false], [0.0125, 0, false],
  ])('a request of (%f, %f) m/s is watched for being stuck: %s', async (left, right, watched) => {
    const pilot = pilotWith({ robot: new ScriptRobot(() => ({}), { wheelBase: 0.25 }), planner: new ScriptPlanner(() => drive(left, right)), stuck: { window: 0.5 } });
    expect((await steps(pilot, 3))[2]!.note === 'stuck: replanning (1)').toBe(watched);
  });

  it('deskews a swept scan with the odometry motion (or SLAM’s when it corrected); the planner sees it deskewed', async () => {
    const ring: [number, number][] = Array.from({ length: 360 }, (_, i) => [i, 2]);
    // 0.025 m a 0.25 s scan: 0.1 m/s forward.
    const tick = (k: number): Tick => ({ odo: { x: 0.025 * k, y: 0, theta: 0 }, returns: ring, swept: true });
    const planner = new ScriptPlanner(() => drive(0.1));
    const f = await steps(pilotWith({ robot: new ScriptRobot(tick), planner }), 3);
    expect([f[0]!.deskew?.source, f[2]!.deskew?.source]).toEqual(['none', 'odometry']);
    expect(f[2]!.deskew!.twist.vx).toBeCloseTo(0.1, 9);
    const want = deskewScan(f[2]!.scan, f[2]!.deskew!.twist, f[2]!.deskew!.accel).ranges;
    expect(Array.from(planner.inputs[2]!.scan.ranges)).toEqual(Array.from(want));
    expect(Array.from(want)).not.toEqual(Array.from(f[2]!.scan.ranges));
    const g = await steps(pilotWith({ robot: new ScriptRobot(tick), slam: new ScriptSlam(() => ({ corrected: true })) }), 3);
    expect(g.map((x) => x.deskew?.source)).toEqual(['none', 'matcher', 'matcher']);
  });
});

describe('Pilot.run and the map ↔ world transforms', () => {
  it('times out at maxSeconds of scan time or after maxSteps, wheels stopped; ends at an outcome or when untilDone says', async () => {
    const robot = new ScriptRobot();
    const pilot = pilotWith({ robot, planner: new ScriptPlanner(() => drive(0.3)) });
    const f = await pilot.run(undefined, { maxSeconds: 1 });
    expect([f.step, f.time, f.command, robot.log.at(-1), pilot.frame, pilot.outcome]).toEqual([5, 1, ZERO, 'stop', f, f.outcome]);
    expect(f.outcome).toEqual({ kind: 'timeout', reason: 'no outcome within 1 s of simulated time' });
    expect((await pilotWith({ planner: new ScriptPlanner(() => drive(0.3)) }).run(undefined, { maxSteps: 3 })).step).toBe(3);
    const done = await pilotWith({ planner: new ScriptPlanner((k) => (k < 3 ? drive(0.3) : { kind: 'done' })) }).run();
    expect([done.step, done.outcome?.kind]).toEqual([4, 'reached']);
    const p = pilotWith({ planner: new ScriptPlanner(() => drive(0.3)) });
    expect([(await p.run((x) => x.step === 2)).step, p.outcome]).toEqual([2, null]);
  });

  it('a start at (1, 2) facing +y: 1 m ahead is map (1, 0), 1 m to its left (0, 1); and back, for any start', () => {
    const start = { x: 1, y: 2, theta: Math.PI / 2 };
    const xy = (p: { x: number; y: number }) => [p.x, p.y];
    near(xy(worldToMap(start, { x: 1, y: 3 })), [1, 0]);
    near(xy(worldToMap(start, { x: 0, y: 2 })), [0, 1]);
    near(xy(mapToWorld(start, { x: 2, y: -1 })), [2, 4]);
    for (const s of [start, { x: -3, y: 0.5, theta: -2.5 }]) near(xy(worldToMap(s, mapToWorld(s, { x: 0.7, y: -1.9 }))), [0.7, -1.9]);
  });
});
