/**
 * The simulated world: wall segments in a uniform-grid spatial index.
 *
 * Ray casting walks the grid cell by cell along the ray (Amanatides & Woo's DDA) and tests
 * only the walls registered in the cells it crosses, stopping at the first cell that
 * contains a hit closer than the cell's exit. Cost therefore depends on how far the ray
 * travels and on the local wall density, not on how many walls the world has. Walls are
 * zero-thickness segments [m]; angles are radians CCW from +x (REP-103).
 */
import type { Pose2 } from '../core/pose.js';
import type { LidarParams } from '../core/params.js';
import { pointSegmentDistanceSq, type Segment } from '../core/segment.js';

/** Tuning of the spatial index. */
export interface WorldIndexOptions {
  /** Grid cell edge [m]; default from the wall density (see chooseCellSize). */
  cellSize?: number;
}

/**
 * Cell edge bounds [m]. Below 0.25 m a 6 m LDS ray crosses too many empty cells; above
 * 2 m a cell holds whole rooms' worth of clutter and each cell visit tests many walls.
 */
export const DEFAULT_MIN_CELL = 0.25;
export const DEFAULT_MAX_CELL = 2;
/** Margin around the walls' bounding box [m], so walls on the border sit inside cells. */
const GRID_MARGIN = 0.5;
/** Tolerance when registering walls in cells [m]: a hit exactly on a cell border must find the wall. */
const REGISTER_EPS = 1e-7;

/**
 * Smallest s ≥ 0 at which the moving point o + s·d comes within r of the segment
 * (x1, y1)–(x2, y2), i.e. enters the capsule around it; Infinity if never.
 * d need not be unit length. A start already inside the capsule returns 0.
 */
function capsuleEntry(
  ox: number,
  oy: number,
  dx: number,
  dy: number,
  r: number,
  x1: number,
  y1: number,
  x2: number,
  y2: number,
): number {
  const r2 = r * r;
  if (pointSegmentDistanceSq(ox, oy, x1, y1, x2, y2) < r2) return 0;
  let best = Infinity;
  const dd = dx * dx + dy * dy;
  if (dd === 0) return best;
  // The two end-point discs.
  for (let k = 0; k < 2; k++) {
    const cx = k === 0 ? x1 : x2;
    const cy = k === 0 ? y1 : y2;
    const fx = ox - cx;
    const fy = oy - cy;
    const b = fx * dx + fy * dy;
    const c = fx * fx + fy * fy - r2;
    const disc = b * b - dd * c;
    if (disc >= 0 && b < 0) {
      const s = (-b - Math.sqrt(disc)) / dd;
      if (s >= 0 && s < best) best = s;
    }
  }
  // The two sides: lines parallel to the segment at distance r.
  const sx = x2 - x1;
  const sy = y2 - y1;
  const len = Math.hypot(sx, sy);
  if (len > 0) {
    const nx = -sy / len;
    const ny = sx / len;
    const dist0 = (ox - x1) * nx + (oy - y1) * ny; // signed distance of the start to the line
    const vel = dx * nx + dy * ny;
    if (vel !== 0) {
      const target = dist0 > 0 ? r : -r;
      const s = (target - dist0) / vel;
      if (s >= 0 && s < best) {
        const along = ((ox + s * dx - x1) * sx + (oy + s * dy - y1) * sy) / (len * len);
        if (along >= 0 && along <= 1) best = s;
      }
    }
  }
  return best;
}

export class World {
  /** Walls packed [x1, y1, x2, y2, …] [m]. */
  readonly walls: Float64Array;
  readonly wallCount: number;
  /** Grid origin (lower-left corner) [m], cell edge [m] and size in cells. */
  readonly minX: number;
  readonly minY: number;
  readonly cellSize: number;
  readonly cols: number;
  readonly rows: number;
  /** CSR cell lists: walls of cell c are cellWalls[cellStart[c] .. cellStart[c + 1]). */
  private readonly cellStart: Int32Array;
  private readonly cellWalls: Int32Array;
  /** Per-wall stamp so a wall spanning several cells is tested once per query. */
  private readonly mark: Uint32Array;
  private stamp = 0;

  constructor(walls: ArrayLike<readonly [number, number, number, number]> | Segment[], opts: WorldIndexOptions = {}) {
    const n = walls.length;
    this.wallCount = n;
    this.walls = new Float64Array(4 * n);
    let minX = Infinity;
    let minY = Infinity;
    let maxX = -Infinity;
    let maxY = -Infinity;
    for (let i = 0; i < n; i++) {
      const w = walls[i]!;
      const a = Array.isArray(w) ? (w as readonly number[]) : [(w as Segment).x1, (w as Segment).y1, (w as Segment).x2, (w as Segment).y2];
      for (let k = 0; k < 4; k++) this.walls[4 * i + k] = a[k]!;
      minX = Math.min(minX, a[0]!, a[2]!);
      maxX = Math.max(maxX, a[0]!, a[2]!);
      minY = Math.min(minY, a[1]!, a[3]!);
      maxY = Math.max(maxY, a[1]!, a[3]!);
    }
    if (n === 0) {
      minX = minY = 0;
      maxX = maxY = 1;
    }
    const cs = opts.cellSize ?? chooseCellSize(n, maxX - minX, maxY - minY);
    this.cellSize = cs;
    this.minX = minX - GRID_MARGIN;
    this.minY = minY - GRID_MARGIN;
    this.cols = Math.max(1, Math.ceil((maxX - minX + 2 * GRID_MARGIN) / cs));
    this.rows = Math.max(1, Math.ceil((maxY - minY + 2 * GRID_MARGIN) / cs));
    this.mark = new Uint32Array(n);

    // Register each wall in every cell it crosses, row band by row band: in a band the
    // segment's x extent is exact, so the cell list is exact (plus a tiny tolerance).
    const counts = new Int32Array(this.cols * this.rows + 1);
    const pass = (emit: (cell: number, wall: number) => void): void => {
      for (let i = 0; i < n; i++) this.forEachCellOfWall(i, emit);
    };
    pass((c) => counts[c + 1]!++);
    for (let c = 0; c < this.cols * this.rows; c++) counts[c + 1]! += counts[c]!;
    this.cellStart = counts;
    this.cellWalls = new Int32Array(counts[this.cols * this.rows]!);
    const fill = counts.slice(0, this.cols * this.rows);
    pass((c, w) => {
      this.cellWalls[fill[c]!++] = w;
    });
  }

  /** Number of (cell, wall) registrations; average walls per occupied cell is a tuning figure. */
  get registrations(): number {
    return this.cellWalls.length;
  }

  /** The wall i as a Segment. */
  wall(i: number): Segment {
    const w = this.walls;
    return { x1: w[4 * i]!, y1: w[4 * i + 1]!, x2: w[4 * i + 2]!, y2: w[4 * i + 3]! };
  }

  private forEachCellOfWall(i: number, emit: (cell: number, wall: number) => void): void {
    const w = this.walls;
    const x1 = w[4 * i]!;
    const y1 = w[4 * i + 1]!;
    const x2 = w[4 * i + 2]!;
    const y2 = w[4 * i + 3]!;
    const cs = this.cellSize;
    const r0 = this.clampRow(Math.floor((Math.min(y1, y2) - REGISTER_EPS - this.minY) / cs));
    const r1 = this.clampRow(Math.floor((Math.max(y1, y2) + REGISTER_EPS - this.minY) / cs));
    for (let r = r0; r <= r1; r++) {
      const yb0 = this.minY + r * cs - REGISTER_EPS;
      const yb1 = this.minY + (r + 1) * cs + REGISTER_EPS;
      let xa: number;
      let xb: number;
      if (y1 === y2) {
        xa = Math.min(x1, x2);
        xb = Math.max(x1, x2);
      } else {
        // Parameters where the segment enters and leaves the band.
        let ta = (yb0 - y1) / (y2 - y1);
        let tb = (yb1 - y1) / (y2 - y1);
        if (ta > tb) [ta, tb] = [tb, ta];
        ta = Math.max(0, ta);
        tb = Math.min(1, tb);
        if (ta > tb) continue;
        const xta = x1 + ta * (x2 - x1);
        const xtb = x1 + tb * (x2 - x1);
        xa = Math.min(xta, xtb);
        xb = Math.max(xta, xtb);
      }
      const c0 = this.clampCol(Math.floor((xa - REGISTER_EPS - this.minX) / cs));
      const c1 = this.clampCol(Math.floor((xb + REGISTER_EPS - this.minX) / cs));
      for (let c = c0; c <= c1; c++) emit(r * this.cols + c, i);
    }
  }

  private clampRow(r: number): number {
    return r < 0 ? 0 : r >= this.rows ? this.rows - 1 : r;
  }

  private clampCol(c: number): number {
    return c < 0 ? 0 : c >= this.cols ? this.cols - 1 : c;
  }

  private nextStamp(): number {
    this.stamp = (this.stamp + 1) >>> 0;
    if (this.stamp === 0) {
      this.mark.fill(0);
      this.stamp = 1;
    }
    return this.stamp;
  }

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

  /** Calls fn once for each wall registered in a cell overlapping the box. */
  private forEachWallNear(xa: number, ya: number, xb: number, yb: number, fn: (i: number) => void): void {
    const cs = this.cellSize;
    const c0 = this.clampCol(Math.floor((xa - this.minX) / cs));
    const c1 = this.clampCol(Math.floor((xb - this.minX) / cs));
    const r0 = this.clampRow(Math.floor((ya - this.minY) / cs));
    const r1 = this.clampRow(Math.floor((yb - this.minY) / cs));
    const gx1 = this.minX + this.cols * cs;
    const gy1 = this.minY + this.rows * cs;
    if (xb < this.minX || yb < this.minY || xa > gx1 || ya > gy1) return;
    const stamp = this.nextStamp();
    for (let r = r0; r <= r1; r++) {
      for (let c = c0; c <= c1; c++) {
        const cell = r * this.cols + c;
        for (let k = this.cellStart[cell]!, end = this.cellStart[cell + 1]!; k < end; k++) {
          const i = this.cellWalls[k]!;
          if (this.mark[i] === stamp) continue;
          this.mark[i] = stamp;
          fn(i);
        }
      }
    }
  }
}

/**
 * Cell edge from the wall density: about the mean spacing sqrt(area / walls), so a cell
 * holds a wall or two, within [DEFAULT_MIN_CELL, DEFAULT_MAX_CELL].
 */
export function chooseCellSize(n: number, width: number, height: number): number {
  if (n === 0) return 1;
  const area = Math.max(width, 1) * Math.max(height, 1);
  const spacing = Math.sqrt(area / n);
  return Math.min(DEFAULT_MAX_CELL, Math.max(DEFAULT_MIN_CELL, spacing));
}
