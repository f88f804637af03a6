/**
 * The walls of a world in a uniform-grid spatial index: every wall is registered in each
 * cell it crosses (compressed cell lists), so a query near a point, along a ray or over a
 * box tests only the walls of the cells it touches. src/sim/world.ts asks the questions.
 *
 * Its size follows the walls, not the box they span: at most CELLS_PER_WALL cells and
 * REGISTRATIONS_PER_WALL registrations per wall (plus a small floor), the cell growing past
 * DEFAULT_MAX_CELL when a few walls span a large box (four walls a kilometre apart get a
 * 32 × 32 grid, not 500 × 500).
 */
import type { Segment } from '../core/segment.js';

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
/** Cells and (cell, wall) registrations allowed per wall, and the floor for a handful of walls. */
export const CELLS_PER_WALL = 16;
export const REGISTRATIONS_PER_WALL = 64;
const MIN_CELL_BUDGET = 1024;
/** Margin around the walls' bounding box [m], so walls on the border sit inside cells. */
const GRID_MARGIN = 0.5;
/** Tolerance when registering walls in cells [m]: a hit exactly on a cell border must find the wall. */
const REGISTER_EPS = 1e-7;

export class WallIndex {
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
  protected readonly cellStart: Int32Array;
  protected readonly cellWalls: Int32Array;
  /** Per-wall stamp so a wall spanning several cells is tested once per query. */
  protected readonly mark: Uint32Array;
  private stamp = 0;

  constructor(walls: ArrayLike<readonly [number, number, number, number]> | Segment[], opts: WorldIndexOptions = {}) {
    const n = walls.length;
    this.wallCount = n;
    this.walls = new Float64Array(4 * n);
    let minX = Infinity;
    let minY = Infinity;
    let maxX = -Infinity;
    let maxY = -Infinity;
    let manhattan = 0;
    for (let i = 0; i < n; i++) {
      const w = walls[i]!;
      const a = Array.isArray(w) ? (w as readonly number[]) : [(w as Segment).x1, (w as Segment).y1, (w as Segment).x2, (w as Segment).y2];
      for (let k = 0; k < 4; k++) this.walls[4 * i + k] = a[k]!;
      manhattan += Math.abs(a[2]! - a[0]!) + Math.abs(a[3]! - a[1]!);
      minX = Math.min(minX, a[0]!, a[2]!);
      maxX = Math.max(maxX, a[0]!, a[2]!);
      minY = Math.min(minY, a[1]!, a[3]!);
      maxY = Math.max(maxY, a[1]!, a[3]!);
    }
    if (n === 0) {
      minX = minY = 0;
      maxX = maxY = 1;
    }
    const cs = opts.cellSize ?? chooseCellSize(n, maxX - minX, maxY - minY, manhattan);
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

  protected clampRow(r: number): number {
    return r < 0 ? 0 : r >= this.rows ? this.rows - 1 : r;
  }

  protected clampCol(c: number): number {
    return c < 0 ? 0 : c >= this.cols ? this.cols - 1 : c;
  }

  protected nextStamp(): number {
    this.stamp = (this.stamp + 1) >>> 0;
    if (this.stamp === 0) {
      this.mark.fill(0);
      this.stamp = 1;
    }
    return this.stamp;
  }

  /** Calls fn once for each wall registered in a cell overlapping the box. */
  protected forEachWallNear(xa: number, ya: number, xb: number, yb: number, fn: (i: number) => void): void {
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
 * holds a wall or two, within [DEFAULT_MIN_CELL, DEFAULT_MAX_CELL]; then no smaller than
 * the budgets allow: cells ≤ CELLS_PER_WALL·n, and registrations (each wall crosses about
 * its Manhattan length / cell + 1 cells) ≤ REGISTRATIONS_PER_WALL·n.
 */
export function chooseCellSize(n: number, width: number, height: number, manhattan = 0): number {
  if (n === 0) return 1;
  const area = Math.max(width, 1) * Math.max(height, 1);
  const spacing = Math.sqrt(area / n);
  const density = Math.min(DEFAULT_MAX_CELL, Math.max(DEFAULT_MIN_CELL, spacing));
  // The grid adds GRID_MARGIN on every side (and a cell of rounding).
  const gridArea = (width + 2 * GRID_MARGIN + DEFAULT_MAX_CELL) * (height + 2 * GRID_MARGIN + DEFAULT_MAX_CELL);
  const byCells = Math.sqrt(gridArea / Math.max(MIN_CELL_BUDGET, CELLS_PER_WALL * n));
  const byRegistrations = manhattan / Math.max(MIN_CELL_BUDGET, (REGISTRATIONS_PER_WALL - 1) * n);
  return Math.max(density, byCells, byRegistrations);
}
