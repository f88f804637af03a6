/**
 * The robot simulator: a scene's walls, the differential-drive body, its odometry and its
 * LDS, stepped synchronously on a fixed physics clock. A scene plus a seed replays exactly.
 *
 * Frames (REP-103/105):
 * - world: the scene's coordinates. `truePose` is in it.
 * - odom: the start pose's frame (thesis 4.2: the start pose is the origin). `odometryPose`
 *   starts at the identity and drifts according to the odometry noise model.
 *
 * Time: `step()` advances one physics tick of 1/physicsHz [s] (default 100 Hz). The LDS
 * rate is independent: `scan()` measures at the current time; SimRobot calls it every
 * 1/rateHz. Wheel commands are held until the next `setWheels`; the actual wheel speeds
 * ramp towards them at maxWheelAccel and saturate at maxWheelSpeed.
 *
 * Collisions: the body is a disc of bodyRadius. Each tick sweeps it along its motion; on
 * contact it stops at the wall (it never passes through one) and keeps its rotation (a disc
 * can always turn). A contact *event* is counted when the body touches a wall after a free
 * tick; pushing on against the wall is the same event. The steppers keep turning while the
 * body is blocked (the wheels slip), so the wheel step counts and the odometry keep
 * advancing: like the real robot, which has no encoders.
 */
import { STOP, type DriveCommand, type Scan } from '../core/types.js';
import type { LidarNoise, LidarParams, OdometryNoise, RobotParams } from '../core/params.js';
import type { Pose2 } from '../core/pose.js';
import { between, compose } from '../core/pose.js';
import { Rng } from '../core/rng.js';
import { wrapAngle } from '../core/angle.js';
import type { Scene } from '../scene/types.js';
import { World } from './world.js';
import { Lds } from './lidar.js';
import { arcStepDistances, clampWheelSpeed, rampWheel, stepLength } from '../core/drive.js';
import { drawSeedMultipliers, OdometryIntegrator, seedPerturb, type SeedMultipliers } from './odometry-noise.js';

export interface SimulatorOptions {
  /** Seed of every random draw; default the scene's `seed`. */
  seed?: number;
  /** Physics rate [Hz]; default DEFAULT_PHYSICS_HZ. */
  physicsHz?: number;
  /**
   * Cast each LDS beam from the pose at that beam's time within the revolution (the head
   * spins while the robot moves) instead of from the pose at the scan stamp. Default: on
   * with the `realistic` LDS noise model (what the real sensor does), off with `seed` (the
   * thesis's simulator) and `none`.
   */
  motionDistortion?: boolean;
  /** A prebuilt World of the scene's walls (lets many simulators share one index). */
  world?: World;
}

/** Realistic means distorted: the `realistic` LDS model spins while the robot moves; the thesis's (`seed`) and `none` do not. */
export function defaultMotionDistortion(scene: Pick<Scene, 'noise'>): boolean {
  return scene.noise.lidar.model === 'realistic';
}

/** 100 Hz: a top-speed tick moves 3 mm, far below the body radius; 20 ticks per 5 Hz scan. */
export const DEFAULT_PHYSICS_HZ = 100;
/** Gap [m] left between the body and a wall it bumps into, so the next tick starts clear. */
const CONTACT_SKIN = 1e-6;

export class Simulator {
  readonly scene: Scene;
  readonly world: World;
  readonly robot: RobotParams;
  readonly lidar: LidarParams;
  readonly lidarNoise: LidarNoise;
  readonly odometryNoise: OdometryNoise;
  readonly seed: number;
  /** Physics tick [s]. */
  readonly dt: number;
  readonly motionDistortion: boolean;

  private ticks = 0;
  private readonly body: Pose2;
  private readonly next: Pose2 = { x: 0, y: 0, theta: 0 };
  private readonly cmd: DriveCommand = { ...STOP };
  private readonly speed: DriveCommand = { ...STOP };
  private readonly wheelDist = { left: 0, right: 0 };
  private readonly odo: OdometryIntegrator;
  /** Exact integration of the wheel motion in the odom frame (what perfect odometry reads). */
  private readonly ideal: Pose2 = { x: 0, y: 0, theta: 0 };
  private readonly lds: Lds;
  private readonly seedRng: Rng;
  private seedMul: SeedMultipliers | null = null;
  private contact = false;
  private contacts = 0;
  private blockedTicks = 0;
  private path = 0;
  private readonly stepLength: number;
  /** Ring buffer of body poses [x, y, θ] at the last ticks (for motion distortion). */
  private readonly hist: Float64Array;
  private readonly histLen: number;

  constructor(scene: Scene, opts: SimulatorOptions = {}) {
    this.scene = scene;
    this.robot = { ...scene.robot };
    this.lidar = { ...scene.lidar };
    this.lidarNoise = { ...scene.noise.lidar };
    this.odometryNoise = { ...scene.noise.odometry };
    this.seed = (opts.seed ?? scene.seed) >>> 0;
    const hz = opts.physicsHz ?? DEFAULT_PHYSICS_HZ;
    if (!(hz > 0)) throw new RangeError(`physicsHz must be positive, got ${hz}`);
    this.dt = 1 / hz;
    this.motionDistortion = opts.motionDistortion ?? defaultMotionDistortion(scene);
    this.world = opts.world ?? new World(scene.walls);
    this.body = { ...scene.start, theta: wrapAngle(scene.start.theta) };
    // Independent streams so that, e.g., changing the beam count leaves odometry noise alone.
    const master = new Rng(this.seed);
    const lidarRng = master.fork();
    const odoRng = master.fork();
    this.seedRng = master.fork();
    this.lds = new Lds(this.world, this.lidar, this.lidarNoise, lidarRng);
    this.odo = new OdometryIntegrator(this.robot, this.odometryNoise, odoRng);
    if (this.odometryNoise.model === 'seed') this.seedMul = drawSeedMultipliers(this.odometryNoise.f, this.seedRng);
    this.stepLength = stepLength(this.robot);
    this.histLen = Math.ceil(hz / this.lidar.rateHz) + 2;
    this.hist = new Float64Array(3 * this.histLen);
    this.record();
  }

  /** Simulated time [s] since the start. */
  get time(): number {
    return this.ticks * this.dt;
  }

  /** Physics ticks since the start. */
  get tickCount(): number {
    return this.ticks;
  }

  /**
   * The true pose in the world frame. With the `seed` odometry model it is the thesis 5.1
   * perturbation of the body pose (redrawn at every scan); otherwise the body pose itself.
   */
  get truePose(): Pose2 {
    if (!this.seedMul) return { ...this.body };
    return this.perturbed(this.body);
  }

  /** The pose the physics moves and collides (equals truePose except under `seed` noise). */
  get bodyPose(): Pose2 {
    return { ...this.body };
  }

  /** The robot's believed pose in the odom frame (start = identity). */
  get odometryPose(): Pose2 {
    return this.odometryNoise.model === 'motion' ? { ...this.odo.pose } : { ...this.ideal };
  }

  /** Contact events so far. */
  get collisions(): number {
    return this.contacts;
  }

  /** True while the body is pressed against a wall (its last tick was blocked). */
  get inContact(): boolean {
    return this.contact;
  }

  /** Ticks in which the body was blocked by a wall. */
  get blockedTickCount(): number {
    return this.blockedTicks;
  }

  /** Distance the body centre actually travelled [m]. */
  get pathLength(): number {
    return this.path;
  }

  /** Wheel slip events of the motion odometry model so far. */
  get slips(): number {
    return this.odo.slips;
  }

  /** The commanded wheel speeds (after clamping to ±maxWheelSpeed) [m/s]. */
  get command(): DriveCommand {
    return { ...this.cmd };
  }

  /** The actual wheel surface speeds after the acceleration ramp [m/s]. */
  get wheelSpeeds(): DriveCommand {
    return { ...this.speed };
  }

  /** Cumulative signed wheel surface distances [m] (what the steppers turned). */
  get wheelDistances(): { left: number; right: number } {
    return { ...this.wheelDist };
  }

  /**
   * Cumulative signed microsteps per wheel, as the firmware counts them:
   * steps = distance / (2π·wheelRadius) · stepsPerRev · microsteps, rounded to whole steps.
   */
  get wheelSteps(): { left: number; right: number } {
    return { left: Math.round(this.wheelDist.left / this.stepLength), right: Math.round(this.wheelDist.right / this.stepLength) };
  }

  /** Sets the wheel speeds [m/s], held until the next command, clamped to ±maxWheelSpeed. */
  setWheels(cmd: DriveCommand): void {
    this.cmd.left = clampWheelSpeed(cmd.left, this.robot.maxWheelSpeed);
    this.cmd.right = clampWheelSpeed(cmd.right, this.robot.maxWheelSpeed);
  }

  /** Advances one physics tick. */
  step(): void {
    const dt = this.dt;
    const r = this.robot;
    const vl0 = this.speed.left;
    const vr0 = this.speed.right;
    this.speed.left = rampWheel(vl0, this.cmd.left, r.maxWheelSpeed, r.maxWheelAccel, dt);
    this.speed.right = rampWheel(vr0, this.cmd.right, r.maxWheelSpeed, r.maxWheelAccel, dt);
    // Speeds change linearly within the tick, so each wheel covers the mean speed · dt.
    this.move(((vl0 + this.speed.left) / 2) * dt, ((vr0 + this.speed.right) / 2) * dt);
  }

  /**
   * Advances one physics tick in which the wheels turn dl, dr [m] (signed surface
   * distances), ignoring setWheels: for a drive that decides the wheel motion itself, like
   * the firmware's step generator in the virtual Due (src/serial/virtual-due.ts).
   */
  stepDistances(dl: number, dr: number): void {
    this.speed.left = dl / this.dt;
    this.speed.right = dr / this.dt;
    this.move(dl, dr);
  }

  private move(dl: number, dr: number): void {
    const r = this.robot;
    this.wheelDist.left += dl;
    this.wheelDist.right += dr;
    this.odo.add(dl, dr);
    arcStepDistances(this.ideal, dl, dr, r.wheelBase, this.ideal);

    if (dl !== 0 || dr !== 0) {
      const b = this.body;
      const nx = this.next;
      arcStepDistances(b, dl, dr, r.wheelBase, nx);
      const mx = nx.x - b.x;
      const my = nx.y - b.y;
      const len = Math.hypot(mx, my);
      // The sweep follows the chord of the tick's arc, which ends where the arc does; the arc
      // bulges from it by len²/(8·radius), micrometres at most: no wall can slip through.
      const s = len > 0 ? this.world.sweepCircle(b.x, b.y, nx.x, nx.y, r.bodyRadius) : Infinity;
      if (s === Infinity) {
        b.x = nx.x;
        b.y = nx.y;
        this.path += len;
        this.contact = false;
      } else {
        const frac = Math.max(0, s - CONTACT_SKIN / len);
        b.x += mx * frac;
        b.y += my * frac;
        this.path += len * frac;
        if (!this.contact) this.contacts++;
        this.contact = true;
        this.blockedTicks++;
      }
      b.theta = nx.theta;
    }
    this.ticks++;
    this.record();
  }

  /** Steps until `time` reaches t [s] (to the last tick not after t). */
  advanceTo(t: number): void {
    const target = Math.floor(t / this.dt + 1e-9);
    while (this.ticks < target) this.step();
  }

  /**
   * One LDS revolution ending now, stamped with the current time. Without motion
   * distortion every beam is cast from the current true pose.
   */
  scan(out?: Float32Array): Scan {
    if (this.seedMul) this.seedMul = drawSeedMultipliers(this.odometryNoise.f, this.seedRng);
    if (!this.motionDistortion) return this.lds.measure(this.truePose, this.time, out);
    const n = this.lidar.beams;
    const ticksPerRev = 1 / (this.lidar.rateHz * this.dt);
    const tmp: Pose2 = { x: 0, y: 0, theta: 0 };
    return this.lds.measureSwept(
      (i, p) => {
        // Beam i fires (n − 1 − i)/n of a revolution before the stamp.
        const ago = Math.min(((n - 1 - i) / n) * ticksPerRev, this.ticks);
        this.bodyAgo(ago, tmp);
        const q = this.seedMul ? this.perturbed(tmp) : tmp;
        p.x = q.x;
        p.y = q.y;
        p.theta = q.theta;
      },
      this.time,
      out,
    );
  }

  private perturbed(bodyWorld: Pose2): Pose2 {
    const start = this.scene.start;
    return compose(start, seedPerturb(between(start, bodyWorld), this.seedMul!));
  }

  private record(): void {
    const k = 3 * (this.ticks % this.histLen);
    this.hist[k] = this.body.x;
    this.hist[k + 1] = this.body.y;
    this.hist[k + 2] = this.body.theta;
  }

  /** Body pose `ago` ticks before now (fractional: linear between ticks, angle unwrapped). */
  private bodyAgo(ago: number, out: Pose2): void {
    const a = Math.min(Math.max(ago, 0), this.histLen - 2);
    const i0 = Math.floor(a);
    const f = a - i0;
    const k0 = 3 * ((this.ticks - i0 + this.histLen * 4) % this.histLen);
    const k1 = 3 * ((this.ticks - i0 - 1 + this.histLen * 4) % this.histLen);
    const h = this.hist;
    out.x = h[k0]! + (h[k1]! - h[k0]!) * f;
    out.y = h[k0 + 1]! + (h[k1 + 1]! - h[k0 + 1]!) * f;
    out.theta = wrapAngle(h[k0 + 2]! + wrapAngle(h[k1 + 2]! - h[k0 + 2]!) * f);
  }
}
