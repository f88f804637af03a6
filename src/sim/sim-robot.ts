/**
 * SimRobot: the simulator behind the Robot interface (src/core/contracts.ts), so the Pilot,
 * SLAM and planners cannot tell it from the real robot. `next()` advances the physics to the
 * next LDS revolution (every 1/rateHz of simulated time) and returns that scan, the
 * odometry at its stamp and, unlike the real robot, the ground truth.
 */
import type { Robot, RobotGone, RobotSample } from '../core/contracts.js';
import type { RobotParams } from '../core/params.js';
import { Rng } from '../core/rng.js';
import { STOP, type DriveCommand } from '../core/types.js';
import type { Scene } from '../scene/types.js';
import { hasFaults, NO_FAULTS, OdometryFaultInjector, type FaultCounts, type OdometryFaultParams } from './odometry-faults.js';
import { Simulator, type SimulatorOptions } from './simulator.js';

export interface SimRobotOptions extends SimulatorOptions {
  /** Simulated seconds after which next() reports the robot gone (default: never). */
  maxSeconds?: number;
  /**
   * Faults of real hardware on what the robot reports (odometry stalls and catch-ups, slips,
   * repeated, dropped or mis-stamped scans, pick-ups), exactly as `rumbo log corrupt --faults`
   * puts them into a log; seeded from the simulator's seed on a stream of their own. The
   * truth is untouched.
   */
  faults?: Partial<OdometryFaultParams>;
}

/** Derives the fault stream's seed from the simulator's, so faults never shift the other draws. */
const FAULT_SEED_SALT = 0x5bd1e995;

export class SimRobot implements Robot {
  readonly sim: Simulator;
  readonly params: RobotParams;
  private revolutions = 0;
  private closed = false;
  private readonly maxSeconds: number;
  private readonly faults: OdometryFaultInjector | null;

  /** Builds a simulator for the scene, or drives one you already have. */
  constructor(scene: Scene | Simulator, opts: SimRobotOptions = {}) {
    this.sim = scene instanceof Simulator ? scene : new Simulator(scene, opts);
    this.params = this.sim.robot;
    this.maxSeconds = opts.maxSeconds ?? Infinity;
    this.revolutions = Math.floor(this.sim.time * this.sim.lidar.rateHz + 1e-9);
    this.faults =
      opts.faults && hasFaults({ ...NO_FAULTS, ...opts.faults }) ? new OdometryFaultInjector(opts.faults, new Rng((this.sim.seed ^ FAULT_SEED_SALT) >>> 0)) : null;
  }

  /** What the faults did so far (null without faults). */
  get faultCounts(): Readonly<FaultCounts> | null {
    return this.faults ? this.faults.counts : null;
  }

  /** Synchronous core of next(): advances to the next revolution and samples it. */
  nextSync(): RobotSample | RobotGone {
    if (this.closed) return { kind: 'disconnected', reason: 'closed' };
    for (;;) {
      const t = (this.revolutions + 1) / this.sim.lidar.rateHz;
      if (t > this.maxSeconds + 1e-9) return { kind: 'disconnected', reason: `time limit of ${this.maxSeconds} s reached` };
      this.revolutions++;
      // The first tick at or after the revolution's end (exact when physicsHz is a multiple of rateHz).
      const target = Math.ceil(t / this.sim.dt - 1e-9);
      while (this.sim.tickCount < target) this.sim.step();
      const scan = this.sim.scan();
      const truth = { pose: this.sim.truePose, collisions: this.sim.collisions };
      if (!this.faults) return { kind: 'scan', scan, odometry: { stamp: scan.stamp, pose: this.sim.odometryPose }, truth };
      const f = this.faults.next({ stamp: scan.stamp, odom: this.sim.odometryPose, ranges: scan.ranges });
      // A lost revolution: the robot drove on under the last command, as a real one would.
      if (!f) continue;
      return { kind: 'scan', scan: { ...scan, stamp: f.stamp, ranges: f.ranges }, odometry: { stamp: f.stamp, pose: f.odom }, truth };
    }
  }

  next(): Promise<RobotSample | RobotGone> {
    return Promise.resolve(this.nextSync());
  }

  drive(cmd: DriveCommand): void {
    if (!this.closed) this.sim.setWheels(cmd);
  }

  stop(): void {
    this.sim.setWheels(STOP);
  }

  close(): Promise<void> {
    this.stop();
    this.closed = true;
    return Promise.resolve();
  }
}
