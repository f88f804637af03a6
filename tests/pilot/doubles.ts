/**
 * Test doubles for the Pilot: a tiny ideal robot (brute-force ray casting, exact kinematics,
 * disc-vs-segment contact) and a SLAM that maps with the odometry pose (which, with this
 * robot, is the true pose): a ground-truth-map SLAM, so planner tests do not depend on
 * SLAM quality.
 */
import type { Robot, RobotGone, RobotSample } from '../../src/core/contracts.js';
import { OracleSlam } from '../../src/pilot/oracle-slam.js';
import { DEFAULT_ROBOT, type RobotParams } from '../../src/core/params.js';
import { between, type Pose2 } from '../../src/core/pose.js';
import { raySegmentDistance, pointSegmentDistance, segment } from '../../src/core/segment.js';
import type { DriveCommand, Scan } from '../../src/core/types.js';
import { box } from '../../src/scene/walls.js';

export type Wall = [number, number, number, number];

export class FakeRobot implements Robot {
  readonly params: RobotParams;
  pose: Pose2;
  time = 0;
  collisions = 0;
  private cmd: DriveCommand = { left: 0, right: 0 };
  private speed: DriveCommand = { left: 0, right: 0 };
  private touching = false;
  private readonly start: Pose2;
  commands: DriveCommand[] = [];

  constructor(
    readonly walls: Wall[],
    start: Pose2,
    params: Partial<RobotParams> = {},
    readonly maxSeconds = Infinity,
  ) {
    this.params = { ...DEFAULT_ROBOT, ...params };
    this.pose = { ...start };
    this.start = { ...start };
  }

  next(): Promise<RobotSample | RobotGone> {
    if (this.time + 0.2 > this.maxSeconds + 1e-9) return Promise.resolve({ kind: 'disconnected', reason: 'time limit' });
    const dt = 0.01;
    for (let k = 0; k < 20; k++) {
      const a = this.params.maxWheelAccel * dt;
      const ramp = (cur: number, want: number): number => cur + Math.max(-a, Math.min(a, want - cur));
      this.speed = { left: ramp(this.speed.left, this.cmd.left), right: ramp(this.speed.right, this.cmd.right) };
      const v = (this.speed.left + this.speed.right) / 2;
      const w = (this.speed.right - this.speed.left) / this.params.wheelBase;
      const th = this.pose.theta + w * dt;
      const nx = this.pose.x + v * Math.cos(th) * dt;
      const ny = this.pose.y + v * Math.sin(th) * dt;
      const hit = this.walls.some((s) => pointSegmentDistance(segment(...s), { x: nx, y: ny }) < this.params.bodyRadius);
      if (hit) {
        if (!this.touching) this.collisions++;
        this.touching = true;
        this.pose = { x: this.pose.x, y: this.pose.y, theta: th };
      } else {
        this.touching = false;
        this.pose = { x: nx, y: ny, theta: th };
      }
      this.time += dt;
    }
    this.time = Math.round(this.time * 100) / 100;
    const ranges = new Float32Array(360);
    for (let i = 0; i < 360; i++) {
      const a = this.pose.theta + (i * Math.PI) / 180;
      let best = Infinity;
      for (const s of this.walls) best = Math.min(best, raySegmentDistance(this.pose.x, this.pose.y, Math.cos(a), Math.sin(a), ...s));
      ranges[i] = best >= 0.15 && best <= 6 ? best : NaN;
    }
    const scan: Scan = { stamp: this.time, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges };
    return Promise.resolve({
      kind: 'scan',
      scan,
      odometry: { stamp: this.time, pose: between(this.start, this.pose) },
      truth: { pose: { ...this.pose }, collisions: this.collisions },
    });
  }
  drive(cmd: DriveCommand): void {
    this.cmd = { ...cmd };
    this.commands.push({ ...cmd });
  }
  stop(): void {
    this.cmd = { left: 0, right: 0 };
  }
  close(): Promise<void> {
    this.stop();
    return Promise.resolve();
  }
}

/**
 * Maps each scan at the odometry pose into a fixed occupancy grid: with FakeRobot's perfect
 * odometry that is the ground-truth map. The oracle SLAM with odometry as its "truth".
 */
export class OdometryMapper extends OracleSlam {
  constructor(half = 12, res = 0.05) {
    super((odometry) => ({ ...odometry.pose }), { minX: -half, minY: -half, maxX: half, maxY: half, resolution: res });
  }
}

/** Walls of an axis-aligned rectangle [x0, y0]–[x1, y1]. */
export const rect = box;
