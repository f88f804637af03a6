/**
 * OracleSlam: a test double of a SLAM engine that knows the true pose (handed in by the
 * caller, e.g. from the simulator) and only builds the map, tracing each scan into a
 * log-odds occupancy grid from that pose. It isolates the planners from SLAM error in
 * tests and benchmarks ("what the planner does with a perfect localisation"). Never for
 * a real robot: it has no truth to read.
 *
 * The grid covers what the scans have reached (grown by GROW_MARGIN_M at a time, within the
 * bounds it is given), not the whole bounds from the start: four walls a kilometre apart are
 * 4·10⁸ cells at 5 cm, the few rooms the robot sees a few hundred thousand.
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

/** Room added around the scans when the grid grows [m]: a few LDS ranges, so it grows rarely. */
const GROW_MARGIN_M = 8;

export class OracleSlam implements SlamEngine {
  readonly name = 'oracle';
  readonly map: SlamMap;
  private g: OccupancyGrid;
  private logOdds: Float32Array;
  private current: Pose2 = { x: 0, y: 0, theta: 0 };
  private readonly poses: Pose2[] = [];
  private ver = 0;

  /** truePose: the robot's true pose in the map frame at the scan just delivered. */
  constructor(
    private readonly truePose: (odometry: Odometry) => Pose2,
    private readonly o: OracleSlamOptions,
  ) {
    this.g = { resolution: o.resolution, originX: o.minX, originY: o.minY, width: 0, height: 0, data: new Int8Array(0) };
    this.logOdds = new Float32Array(0);
    const version = (): number => this.ver;
    this.map = {
      lines: () => [],
      grid: () => this.g,
      get version() {
        return version();
      },
    };
  }

  /** Grows the grid to hold [x0, x1] × [y0, y1] (clipped to the bounds), on the bounds' cell lattice, keeping its cells. */
  private ensure(x0: number, y0: number, x1: number, y1: number): void {
    const { o, g } = this;
    const res = o.resolution;
    const maxW = Math.ceil((o.maxX - o.minX) / res);
    const maxH = Math.ceil((o.maxY - o.minY) / res);
    const cell = (v: number, min: number, n: number): number => Math.max(0, Math.min(n, Math.floor((v - min) / res)));
    const c0 = cell(x0, o.minX, maxW);
    const r0 = cell(y0, o.minY, maxH);
    const c1 = cell(x1, o.minX, maxW - 1) + 1;
    const r1 = cell(y1, o.minY, maxH - 1) + 1;
    const gc0 = Math.round((g.originX - o.minX) / res);
    const gr0 = Math.round((g.originY - o.minY) / res);
    if (g.width > 0 && c0 >= gc0 && r0 >= gr0 && c1 <= gc0 + g.width && r1 <= gr0 + g.height) return;
    const m = Math.ceil(GROW_MARGIN_M / res);
    const nc0 = Math.max(0, Math.min(c0 - m, g.width > 0 ? gc0 : Infinity));
    const nr0 = Math.max(0, Math.min(r0 - m, g.width > 0 ? gr0 : Infinity));
    const nc1 = Math.min(maxW, Math.max(c1 + m, g.width > 0 ? gc0 + g.width : 0));
    const nr1 = Math.min(maxH, Math.max(r1 + m, g.width > 0 ? gr0 + g.height : 0));
    const w = nc1 - nc0;
    const h = nr1 - nr0;
    const data = new Int8Array(w * h).fill(-1);
    const lo = new Float32Array(w * h);
    for (let r = 0; r < g.height; r++) {
      const from = r * g.width;
      const to = (gr0 - nr0 + r) * w + (gc0 - nc0);
      data.set(g.data.subarray(from, from + g.width), to);
      lo.set(this.logOdds.subarray(from, from + g.width), to);
    }
    this.g = { resolution: res, originX: o.minX + nc0 * res, originY: o.minY + nr0 * res, width: w, height: h, data };
    this.logOdds = lo;
  }

  update(scan: Scan, odometry: Odometry): SlamUpdate {
    const p = this.truePose(odometry);
    this.current = { ...p };
    this.poses.push(this.current);
    const hits = transformPointsInPlace(p, scanToPoints(scan));
    let x0 = p.x;
    let y0 = p.y;
    let x1 = p.x;
    let y1 = p.y;
    for (let i = 0; i < hits.length; i += 2) {
      x0 = Math.min(x0, hits[i]!);
      x1 = Math.max(x1, hits[i]!);
      y0 = Math.min(y0, hits[i + 1]!);
      y1 = Math.max(y1, hits[i + 1]!);
    }
    this.ensure(x0, y0, x1, y1);
    const g = this.g;
    const res = g.resolution;
    const cx0 = Math.floor((p.x - g.originX) / res);
    const cy0 = Math.floor((p.y - g.originY) / res);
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
