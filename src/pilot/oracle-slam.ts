/**
 * OracleSlam: a test double of a SLAM engine that knows the true pose (handed in by the
 * caller, e.g. from the simulator) and only builds the map, tracing each scan into a
 * log-odds occupancy grid from that pose. It isolates the planners from SLAM error in
 * tests and benchmarks ("what the planner does with a perfect localisation"). Never for
 * a real robot: it has no truth to read.
 */
import type { SlamEngine, SlamMap, SlamUpdate } from '../core/contracts.js';
import { transformPointsInPlace, type Pose2 } from '../core/pose.js';
import { scanToPoints, type OccupancyGrid, type Odometry, type Scan } from '../core/types.js';

export interface OracleSlamOptions {
  /** Map-frame bounds the grid covers [m]. */
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
  resolution: number;
}

export class OracleSlam implements SlamEngine {
  readonly name = 'oracle';
  readonly map: SlamMap;
  private readonly g: OccupancyGrid;
  private readonly logOdds: Float32Array;
  private current: Pose2 = { x: 0, y: 0, theta: 0 };
  private readonly poses: Pose2[] = [];
  private ver = 0;

  /** truePose: the robot's true pose in the map frame at the scan just delivered. */
  constructor(
    private readonly truePose: (odometry: Odometry) => Pose2,
    o: OracleSlamOptions,
  ) {
    const w = Math.ceil((o.maxX - o.minX) / o.resolution);
    const h = Math.ceil((o.maxY - o.minY) / o.resolution);
    this.g = { resolution: o.resolution, originX: o.minX, originY: o.minY, width: w, height: h, data: new Int8Array(w * h).fill(-1) };
    this.logOdds = new Float32Array(w * h);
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
    const p = this.truePose(odometry);
    this.current = { ...p };
    this.poses.push(this.current);
    const g = this.g;
    const res = g.resolution;
    const cx0 = Math.floor((p.x - g.originX) / res);
    const cy0 = Math.floor((p.y - g.originY) / res);
    const hits = transformPointsInPlace(p, scanToPoints(scan));
    for (let i = 0; i < hits.length; i += 2) {
      const cx1 = Math.floor((hits[i]! - g.originX) / res);
      const cy1 = Math.floor((hits[i + 1]! - g.originY) / res);
      // Bresenham: free cells up to the hit, then the hit cell.
      let x = cx0;
      let y = cy0;
      const dx = Math.abs(cx1 - x);
      const dy = -Math.abs(cy1 - y);
      const sx = x < cx1 ? 1 : -1;
      const sy = y < cy1 ? 1 : -1;
      let err = dx + dy;
      // Leave the last two cells before the hit alone: a ray grazing a wall would otherwise
      // clear the wall's own cells, seen end-on from close by.
      const keep = 2;
      let left = Math.max(dx, -dy) - keep;
      while ((x !== cx1 || y !== cy1) && left-- > 0) {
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
    return { pose: { ...p }, map: this.map, info: { corrected: true, note: 'oracle: true pose', elapsedMs: 0 } };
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
