/**
 * Inserting a scan into a probability grid: every beam is traced cell by cell with the
 * Amanatides–Woo DDA (the grid-exact cousin of Bresenham); the cells it passes get a miss,
 * the cell it ends in a hit. Beams without a return only clear. A cell changes at most once
 * per scan (hits win), so many beams crossing near the sensor do not over-clear it.
 */
import type { Pose2 } from '../../core/pose.js';
import type { ProbabilityGrid } from './probability-grid.js';

/** Cells whose centre is within this many cells of a beam's end share its hit. */
const HIT_RADIUS = 1.2;
/** σ of the hit footprint in cells: 0.5 cell keeps walls one cell thick yet gap-free at 1° beam spacing. */
const HIT_SIGMA = 0.5;
const INV_TWO_SIGMA2 = 1 / (2 * HIT_SIGMA * HIT_SIGMA);
/**
 * Scratch for one scan's hits: flat cell index → largest share, an open-addressing table in typed
 * arrays, emptied per scan (with a Map of numbers, merging the hits took a third of insertion's
 * CPU on fr079).
 */
class CellShares {
  size = 0;
  keys = new Int32Array(1024);
  shares = new Float64Array(1024);
  private slotOf = new Int32Array(1024);
  private slots = new Int32Array(2048).fill(-1);

  clear(): void {
    for (let i = 0; i < this.size; i++) this.slots[this.slotOf[i]!] = -1;
    this.size = 0;
  }

  /** Raises cell k's share to at least `share`. */
  raise(k: number, share: number): void {
    if (2 * (this.size + 1) > this.slots.length) this.grow();
    const mask = this.slots.length - 1;
    let slot = Math.imul(k, 0x9e3779b1) & mask;
    for (;;) {
      const e = this.slots[slot]!;
      if (e < 0) break;
      if (this.keys[e] === k) {
        if (share > this.shares[e]!) this.shares[e] = share;
        return;
      }
      slot = (slot + 1) & mask;
    }
    const e = this.size++;
    this.slots[slot] = e;
    this.slotOf[e] = slot;
    this.keys[e] = k;
    this.shares[e] = share;
  }

  private grow(): void {
    const n = this.size;
    const keys = new Int32Array(this.keys.length * 2);
    const shares = new Float64Array(this.keys.length * 2);
    keys.set(this.keys.subarray(0, n));
    shares.set(this.shares.subarray(0, n));
    this.keys = keys;
    this.shares = shares;
    this.slotOf = new Int32Array(keys.length);
    this.slots = new Int32Array(keys.length * 2).fill(-1);
    const mask = this.slots.length - 1;
    for (let e = 0; e < n; e++) {
      let slot = Math.imul(keys[e]!, 0x9e3779b1) & mask;
      while (this.slots[slot]! >= 0) slot = (slot + 1) & mask;
      this.slots[slot] = e;
      this.slotOf[e] = slot;
    }
  }
}
const splat = new CellShares();

export interface InsertParams {
  hitLogOdds: number;
  missLogOdds: number;
  minLogOdds: number;
  maxLogOdds: number;
  /** The laser's range noise σ = rangeNoiseShare · r + rangeNoiseMin [m] (see traceBeams). */
  rangeNoiseShare?: number;
  rangeNoiseMin?: number;
}

/** Standard normal CDF (Abramowitz & Stegun 7.1.26 erf, |error| < 1.5e-7). */
function normalCdf(z: number): number {
  const x = Math.abs(z) / Math.SQRT2;
  const t = 1 / (1 + 0.3275911 * x);
  const erf = 1 - ((((1.061405429 * t - 1.453152027) * t + 1.421413741) * t - 0.284496736) * t + 0.254829592) * t * Math.exp(-x * x);
  return z >= 0 ? 0.5 * (1 + erf) : 0.5 * (1 - erf);
}
/**
 * A cell d before a return gets Φ(d/σ − BEFORE_SIGMAS) of its miss: half at 2σ before it, and
 * all of it beyond BEFORE_SIGMAS + FULL_SIGMAS (where Φ is 0.999). Φ(d/σ) alone (half a miss
 * at the return itself) still left a wall seen from 12 m at 1 % noise 4 cm too far.
 */
const BEFORE_SIGMAS = 2;
const FULL_SIGMAS = 3;

/** A scan's world box (x0, y0, x1, y1), in a typed array: a closure over four numbers boxed each update on the heap. */
const box = new Float64Array(4);

/** Extends `box` by the points (robot frame, packed) placed at `pose`. */
function extendBox(pose: Pose2, pts: Float64Array): void {
  const c = Math.cos(pose.theta);
  const s = Math.sin(pose.theta);
  for (let i = 0; i + 1 < pts.length; i += 2) {
    const wx = pose.x + c * pts[i]! - s * pts[i + 1]!;
    const wy = pose.y + s * pts[i]! + c * pts[i + 1]!;
    if (wx < box[0]!) box[0] = wx;
    if (wx > box[2]!) box[2] = wx;
    if (wy < box[1]!) box[1] = wy;
    if (wy > box[3]!) box[3] = wy;
  }
}

/**
 * hits / clears: packed [x, y, …] beam end points in the robot frame [m] (the laser sits at
 * the robot origin); `id` must be unique per insertion into this grid (a positive integer).
 */
export function insertScan(
  grid: ProbabilityGrid,
  pose: Pose2,
  hits: Float64Array,
  clears: Float64Array,
  id: number,
  p: InsertParams,
): void {
  box[0] = box[2] = pose.x;
  box[1] = box[3] = pose.y;
  extendBox(pose, hits);
  extendBox(pose, clears);
  // Two cells of margin: DDA rounding may step one cell past the box of its end points.
  const m = 2 * grid.resolution;
  grid.ensureContains(box[0]! - m, box[1]! - m, box[2]! + m, box[3]! + m);
  // Hits first, so a cell that is both hit and crossed in one scan counts as hit.
  splatHits(grid, pose, hits, id, p);
  traceBeams(grid, pose, hits, false, id, p);
  traceBeams(grid, pose, clears, true, id, p);
}

/**
 * A hit is not dropped into the one cell it falls in: every cell within HIT_RADIUS gets a share
 * exp(−d²/2σ²) of it by the distance d from its centre to the beam's end (the largest share
 * over the scan's hits). Sampled back bilinearly, a wall is then a continuous ridge centred on
 * where the beams ended, not a dotted line of cell centres up to half a cell off, a bias and
 * aliasing the matcher would otherwise inherit.
 */
function splatHits(grid: ProbabilityGrid, pose: Pose2, hits: Float64Array, id: number, p: InsertParams): void {
  const c = Math.cos(pose.theta);
  const s = Math.sin(pose.theta);
  const inv = 1 / grid.resolution;
  const w = grid.width;
  splat.clear();
  for (let i = 0; i + 1 < hits.length; i += 2) {
    const u = (pose.x + c * hits[i]! - s * hits[i + 1]! - grid.originX) * inv;
    const v = (pose.y + s * hits[i]! + c * hits[i + 1]! - grid.originY) * inv;
    const i0 = Math.floor(u - HIT_RADIUS);
    const i1 = Math.floor(u + HIT_RADIUS);
    const j0 = Math.floor(v - HIT_RADIUS);
    const j1 = Math.floor(v + HIT_RADIUS);
    for (let j = j0; j <= j1; j++) {
      const dy = j + 0.5 - v;
      for (let ii = i0; ii <= i1; ii++) {
        const dx = ii + 0.5 - u;
        const d2 = dx * dx + dy * dy;
        if (d2 > HIT_RADIUS * HIT_RADIUS) continue;
        splat.raise(j * w + ii, Math.exp(-d2 * INV_TWO_SIGMA2));
      }
    }
  }
  for (let e = 0; e < splat.size; e++) {
    const k = splat.keys[e]!;
    const ix = k % w;
    grid.update(ix, (k - ix) / w, p.hitLogOdds * splat.shares[e]!, id, p.minLogOdds, p.maxLogOdds);
  }
}

/** Misses along every beam from the sensor to its end (the end cell too when `includeEnd`), by DDA. */
function traceBeams(grid: ProbabilityGrid, pose: Pose2, pts: Float64Array, includeEnd: boolean, id: number, p: InsertParams): void {
  const c = Math.cos(pose.theta);
  const s = Math.sin(pose.theta);
  const inv = 1 / grid.resolution;
  const sx = (pose.x - grid.originX) * inv;
  const sy = (pose.y - grid.originY) * inv;
  const { minLogOdds: minL, maxLogOdds: maxL, missLogOdds } = p;
  const { stamp, width } = grid;
  for (let i = 0; i + 1 < pts.length; i += 2) {
    const ex = (pose.x + c * pts[i]! - s * pts[i + 1]! - grid.originX) * inv;
    const ey = (pose.y + s * pts[i]! + c * pts[i + 1]! - grid.originY) * inv;
    let ix = Math.floor(sx);
    let iy = Math.floor(sy);
    const endX = Math.floor(ex);
    const endY = Math.floor(ey);
    const dx = ex - sx;
    const dy = ey - sy;
    const stepX = dx > 0 ? 1 : -1;
    const stepY = dy > 0 ? 1 : -1;
    const tDeltaX = dx !== 0 ? Math.abs(1 / dx) : Infinity;
    const tDeltaY = dy !== 0 ? Math.abs(1 / dy) : Infinity;
    let tMaxX = dx !== 0 ? (dx > 0 ? ix + 1 - sx : sx - ix) * tDeltaX : Infinity;
    let tMaxY = dy !== 0 ? (dy > 0 ? iy + 1 - sy : sy - iy) * tDeltaY : Infinity;
    let n = Math.abs(endX - ix) + Math.abs(endY - iy);
    // A return's range is uncertain by σ(r): a cell just before it was free only if the surface
    // lay beyond it. Counting it free in full eats the near side of a wall seen from afar (1 %
    // noise at 14 m: the wall's ridge 10 cm too far), and scans matched against such walls lag
    // behind along a hall (sim-long: revisits 0.12 m, ATE 8 cm; with ideal ranges 2 mm, 5 mm).
    const range = includeEnd ? 0 : Math.hypot(pts[i]!, pts[i + 1]!);
    const sigma = (p.rangeNoiseShare ?? 0) * range + (p.rangeNoiseMin ?? 0);
    // Cells before this fraction of the beam count free in full (all of them without a noise model).
    const soft = range > 0 && sigma > 0 ? Math.max(0, 1 - ((BEFORE_SIGMAS + FULL_SIGMAS) * sigma) / range) : Infinity;
    let tPrev = 0;
    for (; n > 0; n--) {
      const tExit = Math.min(tMaxX, tMaxY);
      const tMid = 0.5 * (tPrev + Math.min(1, tExit));
      tPrev = tExit;
      // A cell this scan already updated keeps that update (grid.update would refuse it): no weight needed.
      if (stamp[iy * width + ix] !== id) {
        const w = tMid < soft ? 1 : normalCdf(((1 - tMid) * range) / sigma - BEFORE_SIGMAS);
        grid.update(ix, iy, missLogOdds * w, id, minL, maxL);
      }
      if (tMaxX < tMaxY) {
        ix += stepX;
        tMaxX += tDeltaX;
      } else {
        iy += stepY;
        tMaxY += tDeltaY;
      }
    }
    if (includeEnd) grid.update(ix, iy, missLogOdds, id, minL, maxL);
  }
}
