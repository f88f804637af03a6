/**
 * Test doubles for the Pilot: a tiny ideal robot (brute-force ray casting, exact kinematics,
 * disc-vs-segment contact) and a SLAM that maps with the odometry pose (which, with this
 * robot, is the true pose): a ground-truth-map SLAM, so planner tests do not depend on
 * SLAM quality.
 */
import type { Robot, RobotGone, RobotSample, SlamEngine, SlamMap, SlamUpdate } from '../../src/core/contracts.js';
import { DEFAULT_ROBOT, type RobotParams } from '../../src/core/params.js';
import { between, type Pose2 } from '../../src/core/pose.js';
import { raySegmentDistance, pointSegmentDistance, segment } from '../../src/core/segment.js';
import type { DriveCommand, OccupancyGrid, Odometry, Scan } from '../../src/core/types.js';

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

/** Maps each scan at the odometry pose into a fixed occupancy grid (ground truth with FakeRobot). */
export class OdometryMapper implements SlamEngine {
  readonly name = 'odometry-mapper';
  private readonly logOdds: Float32Array;
  private readonly g: OccupancyGrid;
  private current: Pose2 = { x: 0, y: 0, theta: 0 };
  private readonly poses: Pose2[] = [];
  private ver = 0;
  readonly map: SlamMap;

  constructor(half = 12, res = 0.05) {
    const n = Math.round((2 * half) / res);
    this.g = { resolution: res, originX: -half, originY: -half, width: n, height: n, data: new Int8Array(n * n).fill(-1) };
    this.logOdds = new Float32Array(n * n);
    const g = this.g;
    const version = (): number => this.ver;
    this.map = {
      lines: () => [],
      grid: () => g,
      get version() {
        return version();
      },
    };
  }

  update(scan: Scan, odometry: Odometry): SlamUpdate {
    const p = odometry.pose;
    this.current = { ...p };
    this.poses.push(this.current);
    const g = this.g;
    const toCell = (x: number, y: number): [number, number] => [Math.floor((x - g.originX) / g.resolution), Math.floor((y - g.originY) / g.resolution)];
    const [cx0, cy0] = toCell(p.x, p.y);
    for (let i = 0; i < scan.ranges.length; i++) {
      const r = scan.ranges[i]!;
      if (!Number.isFinite(r)) continue;
      const a = p.theta + scan.angleMin + i * scan.angleIncrement;
      const [cx1, cy1] = toCell(p.x + r * Math.cos(a), p.y + r * Math.sin(a));
      // Bresenham from the robot to the hit: free cells, then the hit.
      let x = cx0;
      let y = cy0;
      const dx = Math.abs(cx1 - x);
      const dy = -Math.abs(cy1 - y);
      const sx = x < cx1 ? 1 : -1;
      const sy = y < cy1 ? 1 : -1;
      let err = dx + dy;
      while (x !== cx1 || y !== cy1) {
        this.add(x, y, -0.4);
        const e2 = 2 * err;
        if (e2 >= dy) {
          err += dy;
          x += sx;
        }
        if (e2 <= dx) {
          err += dx;
          y += sy;
        }
      }
      this.add(cx1, cy1, 0.9);
    }
    this.ver++;
    return { pose: { ...p }, map: this.map, info: { corrected: false, note: 'odometry only', elapsedMs: 0 } };
  }

  private add(x: number, y: number, d: number): void {
    const g = this.g;
    if (x < 0 || y < 0 || x >= g.width || y >= g.height) return;
    const i = y * g.width + x;
    const l = Math.max(-4, Math.min(4, this.logOdds[i]! + d));
    this.logOdds[i] = l;
    g.data[i] = Math.round(100 / (1 + Math.exp(-l)));
  }

  pose(): Pose2 {
    return { ...this.current };
  }
  trajectory(): Pose2[] {
    return this.poses.map((p) => ({ ...p }));
  }
}

/** Walls of an axis-aligned rectangle [x0, y0]–[x1, y1]. */
export function rect(x0: number, y0: number, x1: number, y1: number): Wall[] {
  return [
    [x0, y0, x1, y0],
    [x1, y0, x1, y1],
    [x1, y1, x0, y1],
    [x0, y1, x0, y0],
  ];
}
