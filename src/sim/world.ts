/**
 * The simulated world: wall segments in a uniform-grid spatial index (./wall-index.ts).
 *
 * Ray casting walks the grid cell by cell along the ray (Amanatides & Woo's DDA) and tests
 * only the walls registered in the cells it crosses, stopping at the first cell that
 * contains a hit closer than the cell's exit. Cost therefore depends on how far the ray
 * travels and on the local wall density, not on how many walls the world has. Walls are
 * zero-thickness segments [m]; angles are radians CCW from +x (REP-103).
 */
import type { Pose2 } from '../core/pose.js';
import type { LidarParams } from '../core/params.js';
import { pointSegmentDistanceSq } from '../core/segment.js';
import { capsuleEntry } from './capsule.js';
import { WallIndex } from './wall-index.js';

/** The walls, and the questions the simulator asks of them: rays, scans, discs, sweeps. */
export class World extends WallIndex {
  /**
   * Distance [m] along the ray from (ox, oy) at `angle` [rad] to the first wall, or
   * Infinity when no wall lies within maxRange [m].
   */
  castRay(ox: number, oy: number, angle: number, maxRange = Infinity): number {
    return this.castRayDir(ox, oy, Math.cos(angle), Math.sin(angle), maxRange);
  }

  /** Like castRay with a unit direction (dx, dy). Allocation-free. */
  castRayDir(ox: number, oy: number, dx: number, dy: number, maxRange = Infinity): number {
    const cs = this.cellSize;
    const gx0 = this.minX;
    const gy0 = this.minY;
    const gx1 = gx0 + this.cols * cs;
    const gy1 = gy0 + this.rows * cs;
    // Clip the ray to the grid box (slab method).
    let t0 = 0;
    let t1 = maxRange;
    if (dx !== 0) {
      let ta = (gx0 - ox) / dx;
      let tb = (gx1 - ox) / dx;
      if (ta > tb) [ta, tb] = [tb, ta];
      if (ta > t0) t0 = ta;
      if (tb < t1) t1 = tb;
    } else if (ox < gx0 || ox > gx1) return Infinity;
    if (dy !== 0) {
      let ta = (gy0 - oy) / dy;
      let tb = (gy1 - oy) / dy;
      if (ta > tb) [ta, tb] = [tb, ta];
      if (ta > t0) t0 = ta;
      if (tb < t1) t1 = tb;
    } else if (oy < gy0 || oy > gy1) return Infinity;
    if (t0 > t1) return Infinity;

    const px = ox + dx * t0;
    const py = oy + dy * t0;
    let cx = Math.floor((px - gx0) / cs);
    let cy = Math.floor((py - gy0) / cs);
    cx = cx < 0 ? 0 : cx >= this.cols ? this.cols - 1 : cx;
    cy = cy < 0 ? 0 : cy >= this.rows ? this.rows - 1 : cy;
    const stepX = dx > 0 ? 1 : -1;
    const stepY = dy > 0 ? 1 : -1;
    let tMaxX = dx !== 0 ? (gx0 + (cx + (dx > 0 ? 1 : 0)) * cs - ox) / dx : Infinity;
    let tMaxY = dy !== 0 ? (gy0 + (cy + (dy > 0 ? 1 : 0)) * cs - oy) / dy : Infinity;
    const tDeltaX = dx !== 0 ? cs / Math.abs(dx) : Infinity;
    const tDeltaY = dy !== 0 ? cs / Math.abs(dy) : Infinity;

    const stamp = this.nextStamp();
    const mark = this.mark;
    const w = this.walls;
    const start = this.cellStart;
    const list = this.cellWalls;
    const cols = this.cols;
    let best = Infinity;
    for (;;) {
      const cell = cy * cols + cx;
      for (let k = start[cell]!, end = start[cell + 1]!; k < end; k++) {
        const i = list[k]!;
        if (mark[i] === stamp) continue;
        mark[i] = stamp;
        const x1 = w[4 * i]!;
        const y1 = w[4 * i + 1]!;
        const sx = w[4 * i + 2]! - x1;
        const sy = w[4 * i + 3]! - y1;
        const den = dx * sy - dy * sx;
        if (den === 0) continue;
        const qx = x1 - ox;
        const qy = y1 - oy;
        const t = (qx * sy - qy * sx) / den;
        if (t < 0 || t >= best) continue;
        const u = (qx * dy - qy * dx) / den;
        if (u < 0 || u > 1) continue;
        best = t;
      }
      const exit = tMaxX < tMaxY ? tMaxX : tMaxY;
      if (best <= exit || exit >= t1) break;
      if (tMaxX < tMaxY) {
        cx += stepX;
        if (cx < 0 || cx >= cols) break;
        tMaxX += tDeltaX;
      } else {
        cy += stepY;
        if (cy < 0 || cy >= this.rows) break;
        tMaxY += tDeltaY;
      }
    }
    return best <= maxRange ? best : Infinity;
  }

  /**
   * Ideal ranges of a full revolution from `pose` into `out` (length lidar.beams): beam i
   * points at pose.theta + mountYaw + i·2π/beams. No hit within rangeMax → Infinity (the
   * LDS model turns it and out-of-range values into NaN). Allocation-free.
   */
  castScan(pose: Pose2, lidar: LidarParams, out: Float32Array): Float32Array {
    const n = lidar.beams;
    const dirs = this.beamTable(n);
    // Rotate the unit beam table by the sensor heading: two trig calls per scan, not per beam.
    const a0 = pose.theta + lidar.mountYaw;
    const c = Math.cos(a0);
    const s = Math.sin(a0);
    for (let i = 0; i < n; i++) {
      const bx = dirs[2 * i]!;
      const by = dirs[2 * i + 1]!;
      out[i] = this.castRayDir(pose.x, pose.y, c * bx - s * by, s * bx + c * by, lidar.rangeMax);
    }
    return out;
  }

  private tableBeams = 0;
  private table = new Float64Array(0);

  /** Unit directions [cos, sin] of i·2π/n, cached for the last n used. */
  private beamTable(n: number): Float64Array {
    if (this.tableBeams !== n) {
      this.table = new Float64Array(2 * n);
      for (let i = 0; i < n; i++) {
        const a = (i * 2 * Math.PI) / n;
        this.table[2 * i] = Math.cos(a);
        this.table[2 * i + 1] = Math.sin(a);
      }
      this.tableBeams = n;
    }
    return this.table;
  }

  /**
   * Index of a wall that the disc of radius r at (x, y) overlaps (distance < r), or −1.
   * When several do, the lowest index.
   */
  circleHitsWall(x: number, y: number, r: number): number {
    const r2 = r * r;
    let found = -1;
    this.forEachWallNear(x - r, y - r, x + r, y + r, (i) => {
      const w = this.walls;
      if ((found === -1 || i < found) && pointSegmentDistanceSq(x, y, w[4 * i]!, w[4 * i + 1]!, w[4 * i + 2]!, w[4 * i + 3]!) < r2) found = i;
    });
    return found;
  }

  /**
   * Distance [m] from (x, y) to the nearest wall and its index; {Infinity, −1} without walls.
   * Searches rings of cells outwards, so it is cheap near walls.
   */
  nearestWall(x: number, y: number): { distance: number; index: number } {
    const cs = this.cellSize;
    const cx = Math.floor((x - this.minX) / cs);
    const cy = Math.floor((y - this.minY) / cs);
    let best2 = Infinity;
    let index = -1;
    const w = this.walls;
    const test = (i: number): void => {
      const d2 = pointSegmentDistanceSq(x, y, w[4 * i]!, w[4 * i + 1]!, w[4 * i + 2]!, w[4 * i + 3]!);
      if (d2 < best2 || (d2 === best2 && i < index)) {
        best2 = d2;
        index = i;
      }
    };
    if (cx < 0 || cy < 0 || cx >= this.cols || cy >= this.rows) {
      for (let i = 0; i < this.wallCount; i++) test(i);
      return { distance: Math.sqrt(best2), index };
    }
    const stamp = this.nextStamp();
    const maxRing = Math.max(this.cols, this.rows);
    for (let ring = 0; ring <= maxRing; ring++) {
      for (let ry = cy - ring; ry <= cy + ring; ry++) {
        if (ry < 0 || ry >= this.rows) continue;
        const edge = ry === cy - ring || ry === cy + ring;
        for (let rx = cx - ring; rx <= cx + ring; rx += edge ? 1 : 2 * ring) {
          if (rx >= 0 && rx < this.cols) {
            const cell = ry * this.cols + rx;
            for (let k = this.cellStart[cell]!, end = this.cellStart[cell + 1]!; k < end; k++) {
              const i = this.cellWalls[k]!;
              if (this.mark[i] === stamp) continue;
              this.mark[i] = stamp;
              test(i);
            }
          }
          if (ring === 0) break;
        }
      }
      // Every cell beyond this ring is at least ring·cs away from the point.
      if (best2 <= (ring * cs) * (ring * cs)) break;
    }
    return { distance: Math.sqrt(best2), index };
  }

  /** Distance [m] from (x, y) to the nearest wall (Infinity without walls). */
  nearestWallDistance(x: number, y: number): number {
    return this.nearestWall(x, y).distance;
  }

  /**
   * Sweeps the disc of radius r from (x0, y0) to (x1, y1) and returns the fraction s in
   * [0, 1] of the move at which it first touches a wall, or Infinity when the whole move is
   * free. A disc that already overlaps a wall gets 0 unless the move takes it away from
   * that wall (so a robot touching a wall can always back off).
   */
  sweepCircle(x0: number, y0: number, x1: number, y1: number, r: number): number {
    const dx = x1 - x0;
    const dy = y1 - y0;
    const w = this.walls;
    const r2 = r * r;
    let best = Infinity;
    // Inline cell walk (no closure): this runs once per physics tick.
    const cs = this.cellSize;
    const xa = Math.min(x0, x1) - r;
    const ya = Math.min(y0, y1) - r;
    const xb = Math.max(x0, x1) + r;
    const yb = Math.max(y0, y1) + r;
    if (xb < this.minX || yb < this.minY || xa > this.minX + this.cols * cs || ya > this.minY + this.rows * cs) return best;
    const c0 = this.clampCol(Math.floor((xa - this.minX) / cs));
    const c1 = this.clampCol(Math.floor((xb - this.minX) / cs));
    const q0 = this.clampRow(Math.floor((ya - this.minY) / cs));
    const q1 = this.clampRow(Math.floor((yb - this.minY) / cs));
    const stamp = this.nextStamp();
    const mark = this.mark;
    for (let q = q0; q <= q1; q++) {
      for (let c = c0; c <= c1; c++) {
        const cell = q * this.cols + c;
        for (let k = this.cellStart[cell]!, end = this.cellStart[cell + 1]!; k < end; k++) {
          const i = this.cellWalls[k]!;
          if (mark[i] === stamp) continue;
          mark[i] = stamp;
          const ax = w[4 * i]!;
          const ay = w[4 * i + 1]!;
          const bx = w[4 * i + 2]!;
          const by = w[4 * i + 3]!;
          const d0 = pointSegmentDistanceSq(x0, y0, ax, ay, bx, by);
          if (d0 < r2) {
            // Already overlapping (numerical contact): only moves that do not go deeper pass.
            if (pointSegmentDistanceSq(x1, y1, ax, ay, bx, by) < d0) best = 0;
            continue;
          }
          const sHit = capsuleEntry(x0, y0, dx, dy, r, ax, ay, bx, by);
          if (sHit <= 1 && sHit < best) best = sHit;
        }
      }
    }
    return best;
  }
}
