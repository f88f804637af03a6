/**
 * The global occupancy grid: every submap drawn at its optimised pose and their log-odds
 * summed (so loop closure re-renders the map for free: submaps move, their insides don't).
 * Output follows ROS nav_msgs/OccupancyGrid: 0..100 percent, −1 unknown.
 *
 * Planners ask for the grid after every scan, and most submaps are finished and have not
 * moved since the last call, so `MapRenderer` keeps their summed log-odds in a padded layer
 * and only draws what is new or live on top; the layer is rebuilt when a finished submap
 * moves by more than a quarter cell (pose graph optimisation) or the map outgrows the
 * padding. Map cells are addressed by global integer indices, so the incremental render is
 * identical to the full render of the submaps at the poses they were drawn at.
 */
import type { Pose2 } from '../../core/pose.js';
import type { OccupancyGrid } from '../../core/types.js';
import { BYTE_TO_LOG_ODDS, type FrozenGrid } from './frozen-grid.js';

export interface PlacedSubmap {
  grid: FrozenGrid;
  /** Transform from the submap's (local) frame to the map frame. */
  toMap: Pose2;
}

/** Cell-index bounds [ix0, ix1] × [iy0, iy1] of a placed submap, in global map cells. */
interface CellBox {
  ix0: number;
  iy0: number;
  ix1: number;
  iy1: number;
}

/** Summed log-odds over a window of global cells starting at (ix0, iy0). */
interface Layer {
  ix0: number;
  iy0: number;
  width: number;
  height: number;
  sum: Float32Array;
  seen: Uint8Array;
}

/** The four corners of a submap grid placed by `toMap`, in map coordinates [x0, y0, …, x3, y3]. */
function placedCorners(g: FrozenGrid, toMap: Pose2): number[] {
  const c = Math.cos(toMap.theta);
  const s = Math.sin(toMap.theta);
  const xs = [g.originX, g.originX + g.width * g.resolution];
  const ys = [g.originY, g.originY + g.height * g.resolution];
  const out: number[] = [];
  for (const ly of ys) for (const lx of xs) out.push(toMap.x + c * lx - s * ly, toMap.y + s * lx + c * ly);
  return out;
}

function placedBox({ grid: g, toMap: T }: PlacedSubmap, resolution: number): CellBox | null {
  if (g.width === 0) return null;
  const k = placedCorners(g, T);
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (let i = 0; i < k.length; i += 2) {
    x0 = Math.min(x0, k[i]!); y0 = Math.min(y0, k[i + 1]!); x1 = Math.max(x1, k[i]!); y1 = Math.max(y1, k[i + 1]!);
  }
  return { ix0: Math.floor(x0 / resolution), iy0: Math.floor(y0 / resolution), ix1: Math.ceil(x1 / resolution), iy1: Math.ceil(y1 / resolution) };
}

function union(a: CellBox | null, b: CellBox | null): CellBox | null {
  if (!a) return b;
  if (!b) return a;
  return { ix0: Math.min(a.ix0, b.ix0), iy0: Math.min(a.iy0, b.iy0), ix1: Math.max(a.ix1, b.ix1), iy1: Math.max(a.iy1, b.iy1) };
}

function newLayer(box: CellBox): Layer {
  const width = box.ix1 - box.ix0 + 1;
  const height = box.iy1 - box.iy0 + 1;
  return { ix0: box.ix0, iy0: box.iy0, width, height, sum: new Float32Array(width * height), seen: new Uint8Array(width * height) };
}

/** Adds one placed submap's log-odds into the layer (nearest-neighbour inverse mapping). */
function accumulate(layer: Layer, placed: PlacedSubmap, resolution: number): void {
  const box = placedBox(placed, resolution);
  if (!box) return;
  const { grid: g, toMap: T } = placed;
  const c = Math.cos(T.theta);
  const s = Math.sin(T.theta);
  const cx0 = Math.max(0, box.ix0 - layer.ix0);
  const cy0 = Math.max(0, box.iy0 - layer.iy0);
  const cx1 = Math.min(layer.width - 1, box.ix1 - layer.ix0);
  const cy1 = Math.min(layer.height - 1, box.iy1 - layer.iy0);
  const inv = 1 / g.resolution;
  const { sum, seen, width } = layer;
  for (let cy = cy0; cy <= cy1; cy++) {
    const wy = (layer.iy0 + cy + 0.5) * resolution - T.y;
    for (let cx = cx0; cx <= cx1; cx++) {
      const wx = (layer.ix0 + cx + 0.5) * resolution - T.x;
      const lx = c * wx + s * wy;
      const ly = -s * wx + c * wy;
      const ix = Math.floor((lx - g.originX) * inv);
      const iy = Math.floor((ly - g.originY) * inv);
      if (ix < 0 || iy < 0 || ix >= g.width || iy >= g.height) continue;
      const v = g.data[iy * g.width + ix]!;
      if (v === 0) continue;
      const k = cy * width + cx;
      sum[k]! += BYTE_TO_LOG_ODDS[v]!;
      seen[k] = 1;
    }
  }
}

/** The window `box` of a layer (plus extra submaps drawn on top) as a ROS grid. */
function toOccupancy(layer: Layer, box: CellBox, extra: PlacedSubmap[], resolution: number): OccupancyGrid {
  const out = newLayer(box);
  const dx = box.ix0 - layer.ix0;
  const dy = box.iy0 - layer.iy0;
  for (let y = 0; y < out.height; y++) {
    const src = (y + dy) * layer.width + dx;
    out.sum.set(layer.sum.subarray(src, src + out.width), y * out.width);
    out.seen.set(layer.seen.subarray(src, src + out.width), y * out.width);
  }
  for (const p of extra) accumulate(out, p, resolution);
  const data = new Int8Array(out.width * out.height);
  for (let k = 0; k < data.length; k++) {
    data[k] = out.seen[k] ? Math.round(100 / (1 + Math.exp(-out.sum[k]!))) : -1;
  }
  return { resolution, originX: box.ix0 * resolution, originY: box.iy0 * resolution, width: out.width, height: out.height, data };
}

function emptyGrid(resolution: number): OccupancyGrid {
  return { resolution, originX: 0, originY: 0, width: 0, height: 0, data: new Int8Array(0) };
}

/** Renders all submaps from scratch. */
export function renderSubmaps(placed: PlacedSubmap[], resolution: number): OccupancyGrid {
  let box: CellBox | null = null;
  for (const p of placed) box = union(box, placedBox(p, resolution));
  if (!box) return emptyGrid(resolution);
  const layer = newLayer(box);
  for (const p of placed) accumulate(layer, p, resolution);
  return toOccupancy(layer, box, [], resolution);
}

/** Margin of the cached layer [cells]: 10 m at 5 cm, so a growing map rarely forces a rebuild. */
const DEFAULT_PADDING_CELLS = 200;

/** A quarter cell: 1.25 cm at 5 cm, well inside what a planner's inflation margin absorbs. */
const DEFAULT_MOVE_TOLERANCE_CELLS = 0.25;

/** How far [cells] any corner of a submap moves between the drawn placement and `toMap`. */
function movedCells(drawn: PlacedSubmap, toMap: Pose2, resolution: number): number {
  const a = placedCorners(drawn.grid, drawn.toMap);
  const b = placedCorners(drawn.grid, toMap);
  let worst = 0;
  for (let i = 0; i < a.length; i += 2) worst = Math.max(worst, Math.hypot(b[i]! - a[i]!, b[i + 1]! - a[i + 1]!));
  return worst / resolution;
}

/**
 * Incremental renderer: finished submaps cached in a layer, live ones drawn per call.
 *
 * Where a finished submap is drawn is settled by `commit`, which GridSlam calls at the end of
 * every update, not by when someone asks for the grid: the grid of a given update is then the
 * same whether the planner, a view or nobody asked for the ones before it (the web app fetches
 * the grid on the wall clock; a replay must not depend on that).
 */
export class MapRenderer {
  private layer: Layer | null = null;
  /** Finished submaps in the layer, in drawing order, with the pose they were drawn at. */
  private drawn: PlacedSubmap[] = [];
  /** Where each finished submap is to be drawn (settled by commit). */
  private committed: Pose2[] = [];
  /** A committed pose moved: the layer must be redrawn. */
  private stale = false;
  /** Layer rebuilds and incremental renders so far (for benchmarks and tests). */
  readonly stats = { rebuilds: 0, incremental: 0 };

  constructor(
    private readonly resolution: number,
    private readonly paddingCells = DEFAULT_PADDING_CELLS,
    /**
     * A finished submap that moved less than this [cells] since it was drawn is not redrawn:
     * pose graph optimisation nudges every submap by millimetres, and redrawing all of them
     * for that would cost more than the rest of a planning step. 0 = always exact.
     */
    private readonly moveToleranceCells = DEFAULT_MOVE_TOLERANCE_CELLS,
  ) {}

  /**
   * Settles where the finished submaps are drawn: new ones where they are now; all of them
   * where they are now as soon as one has moved more than the tolerance from where it was
   * settled. `finished` keeps its order from call to call (new ones appended).
   */
  commit(finished: readonly PlacedSubmap[]): void {
    const c = this.committed;
    let moved = finished.length < c.length;
    for (let i = 0; i < c.length && !moved; i++) moved = movedCells({ grid: finished[i]!.grid, toMap: c[i]! }, finished[i]!.toMap, this.resolution) > this.moveToleranceCells;
    if (moved) {
      this.committed = finished.map((f) => ({ ...f.toMap }));
      this.stale = true;
      return;
    }
    for (let i = c.length; i < finished.length; i++) c.push({ ...finished[i]!.toMap });
  }

  /**
   * `finished` must keep its order from call to call (new ones appended), and its grids
   * must not change once finished; `live` submaps are drawn after them on every call, where
   * they are now. Finished ones are drawn where the last commit put them.
   */
  render(finished: PlacedSubmap[], live: PlacedSubmap[]): OccupancyGrid {
    const r = this.resolution;
    this.commit(finished);
    const placed = finished.map((f, i) => ({ grid: f.grid, toMap: this.committed[i]! }));
    let box: CellBox | null = null;
    for (const p of placed) box = union(box, placedBox(p, r));
    for (const p of live) box = union(box, placedBox(p, r));
    if (!box) return emptyGrid(r);
    if (!this.layerStillValid(placed, box)) this.rebuild(box);
    else this.stats.incremental++;
    for (let i = this.drawn.length; i < placed.length; i++) {
      accumulate(this.layer!, placed[i]!, r);
      this.drawn.push(placed[i]!);
    }
    return toOccupancy(this.layer!, box, live, r);
  }

  private layerStillValid(placed: PlacedSubmap[], box: CellBox): boolean {
    const L = this.layer;
    if (!L || this.stale || placed.length < this.drawn.length) return false;
    if (box.ix0 < L.ix0 || box.iy0 < L.iy0 || box.ix1 >= L.ix0 + L.width || box.iy1 >= L.iy0 + L.height) return false;
    for (let i = 0; i < this.drawn.length; i++) if (this.drawn[i]!.grid !== placed[i]!.grid) return false;
    return true;
  }

  private rebuild(box: CellBox): void {
    const pad = this.paddingCells;
    this.layer = newLayer({ ix0: box.ix0 - pad, iy0: box.iy0 - pad, ix1: box.ix1 + pad, iy1: box.iy1 + pad });
    this.drawn = [];
    this.stale = false;
    this.stats.rebuilds++;
  }
}
