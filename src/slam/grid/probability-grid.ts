/**
 * A log-odds occupancy grid that grows as the robot explores (no fixed size). Cell (ix, iy)
 * covers world [originX + ix·res, originX + (ix+1)·res) × [originY + iy·res, …), row-major,
 * +x along a row (the ROS OccupancyGrid layout). Growth happens in blocks of GROW_CELLS so
 * a scan that leaves the grid costs one copy, not one per beam.
 *
 * Alongside the log-odds it keeps, for the scan matcher:
 *  - `prob`: the matching field per cell, matchValue(p) (UNKNOWN_MATCH_PROB where never
 *    seen), so the matcher's bilinear lookups cost no exp();
 *  - `coarse`: per COARSE×COARSE block, an upper bound of `prob` (raised on every update,
 *    never lowered) used by the coarse correlative search.
 */

/**
 * Probability the matcher reads for never-seen cells: between known free (≤ 0.45) and
 * occupied, so scans are neither pulled into the unknown nor pushed out of it. Unknown read
 * as free (both 0) would give symmetric ridges, but loses track on the shared logs where walls
 * are seen once: the free-space evidence matters for matching.
 */
import type { MatchGrid } from './match-grid.js';
export const UNKNOWN_MATCH_PROB = 0.4;

/** The matching field of an occupancy probability (the probability itself). */
export function matchValue(p: number): number {
  return p;
}
/** Coarse level block edge in cells (5 cm → 20 cm). */
export const COARSE = 4;
/** Growth granularity in cells; a multiple of COARSE so coarse blocks stay aligned. */
const GROW_CELLS = 64;

/** matchValue(sigmoid) table over log-odds [-8, 8] in steps of 1/256 (far below the 1/254 resolution kept on export). */
const LOGIT_TABLE_MIN = -8;
const LOGIT_TABLE_SCALE = 256;
const LOGIT_TABLE_SIZE = 16 * LOGIT_TABLE_SCALE + 1;
const LOGIT_TABLE: Float32Array = (() => {
  const t = new Float32Array(LOGIT_TABLE_SIZE);
  for (let k = 0; k < LOGIT_TABLE_SIZE; k++) t[k] = matchValue(1 / (1 + Math.exp(-(LOGIT_TABLE_MIN + k / LOGIT_TABLE_SCALE))));
  return t;
})();

export class ProbabilityGrid {
  readonly resolution: number;
  /** World coordinates of the lower-left corner of cell (0, 0) [m]. */
  originX = 0;
  originY = 0;
  width = 0;
  height = 0;
  /** Log-odds per cell; NaN = never observed. */
  logOdds = new Float32Array(0);
  prob = new Float32Array(0);
  /** Last insertion that touched the cell (so a cell is updated at most once per scan). */
  stamp = new Uint32Array(0);
  coarseWidth = 0;
  coarseHeight = 0;
  coarse = new Float32Array(0);
  /** Bounding box of observed cells (inclusive), for cropping on export. */
  minIx = Infinity;
  minIy = Infinity;
  maxIx = -Infinity;
  maxIy = -Infinity;

  constructor(resolution: number) {
    this.resolution = resolution;
  }

  /** Grows the grid (if needed) so that the world box [x0, x1] × [y0, y1] lies inside. */
  ensureContains(x0: number, y0: number, x1: number, y1: number): void {
    const r = this.resolution;
    if (this.width === 0) {
      const ix0 = Math.floor(x0 / r / GROW_CELLS) * GROW_CELLS - GROW_CELLS;
      const iy0 = Math.floor(y0 / r / GROW_CELLS) * GROW_CELLS - GROW_CELLS;
      const ix1 = Math.ceil(x1 / r / GROW_CELLS) * GROW_CELLS + GROW_CELLS;
      const iy1 = Math.ceil(y1 / r / GROW_CELLS) * GROW_CELLS + GROW_CELLS;
      this.allocate(ix0, iy0, ix1 - ix0, iy1 - iy0, 0, 0);
      return;
    }
    // Work in global cell indices relative to world 0 (origins are multiples of GROW_CELLS cells).
    const gx = Math.round(this.originX / r);
    const gy = Math.round(this.originY / r);
    const need0x = Math.floor(x0 / r);
    const need0y = Math.floor(y0 / r);
    const need1x = Math.floor(x1 / r);
    const need1y = Math.floor(y1 / r);
    if (need0x >= gx && need0y >= gy && need1x < gx + this.width && need1y < gy + this.height) return;
    const nx0 = need0x < gx ? Math.floor((need0x - GROW_CELLS) / GROW_CELLS) * GROW_CELLS : gx;
    const ny0 = need0y < gy ? Math.floor((need0y - GROW_CELLS) / GROW_CELLS) * GROW_CELLS : gy;
    const nx1 = need1x >= gx + this.width ? Math.ceil((need1x + GROW_CELLS) / GROW_CELLS) * GROW_CELLS : gx + this.width;
    const ny1 = need1y >= gy + this.height ? Math.ceil((need1y + GROW_CELLS) / GROW_CELLS) * GROW_CELLS : gy + this.height;
    this.allocate(nx0, ny0, nx1 - nx0, ny1 - ny0, gx - nx0, gy - ny0);
  }

  private allocate(gx0: number, gy0: number, w: number, h: number, offX: number, offY: number): void {
    const lo = new Float32Array(w * h).fill(NaN);
    const pr = new Float32Array(w * h).fill(UNKNOWN_MATCH_PROB);
    const st = new Uint32Array(w * h);
    const cw = w / COARSE;
    const ch = h / COARSE;
    const co = new Float32Array(cw * ch).fill(UNKNOWN_MATCH_PROB);
    for (let y = 0; y < this.height; y++) {
      const src = y * this.width;
      const dst = (y + offY) * w + offX;
      lo.set(this.logOdds.subarray(src, src + this.width), dst);
      pr.set(this.prob.subarray(src, src + this.width), dst);
      st.set(this.stamp.subarray(src, src + this.width), dst);
    }
    const cOffX = offX / COARSE;
    const cOffY = offY / COARSE;
    for (let y = 0; y < this.coarseHeight; y++) {
      const src = y * this.coarseWidth;
      co.set(this.coarse.subarray(src, src + this.coarseWidth), (y + cOffY) * cw + cOffX);
    }
    this.minIx += offX;
    this.maxIx += offX;
    this.minIy += offY;
    this.maxIy += offY;
    this.logOdds = lo;
    this.prob = pr;
    this.stamp = st;
    this.coarse = co;
    this.coarseWidth = cw;
    this.coarseHeight = ch;
    this.width = w;
    this.height = h;
    this.originX = gx0 * this.resolution;
    this.originY = gy0 * this.resolution;
  }

  /**
   * Adds `delta` log-odds to cell (ix, iy), once per insertion `id`.
   * Returns false when the cell was already updated by this insertion.
   */
  update(ix: number, iy: number, delta: number, id: number, minL: number, maxL: number): boolean {
    const i = iy * this.width + ix;
    if (this.stamp[i] === id) return false;
    this.stamp[i] = id;
    const old = this.logOdds[i]!;
    let l = (old !== old ? 0 : old) + delta;
    if (l < minL) l = minL;
    else if (l > maxL) l = maxL;
    this.logOdds[i] = l;
    // Table lookup instead of exp(): the hot loop of insertion runs this for every traversed cell.
    const t = Math.round((l - LOGIT_TABLE_MIN) * LOGIT_TABLE_SCALE);
    const p = LOGIT_TABLE[t < 0 ? 0 : t >= LOGIT_TABLE_SIZE ? LOGIT_TABLE_SIZE - 1 : t]!;
    this.prob[i] = p;
    const c = ((iy / COARSE) | 0) * this.coarseWidth + ((ix / COARSE) | 0);
    if (p > this.coarse[c]!) this.coarse[c] = p;
    if (ix < this.minIx) this.minIx = ix;
    if (ix > this.maxIx) this.maxIx = ix;
    if (iy < this.minIy) this.minIy = iy;
    if (iy > this.maxIy) this.maxIy = iy;
    return true;
  }

  /** True until a cell has been observed. */
  get empty(): boolean {
    return this.maxIx < this.minIx;
  }
}

/** The matcher's two views of a live submap grid: coarse (for correlative search) and fine. */
export function matchFields(g: ProbabilityGrid): { coarse: MatchGrid; fine: MatchGrid } {
  const coarse: MatchGrid = {
    resolution: g.resolution * COARSE,
    originX: g.originX,
    originY: g.originY,
    width: g.coarseWidth,
    height: g.coarseHeight,
    values: g.coarse,
    outside: UNKNOWN_MATCH_PROB,
  };
  const fine: MatchGrid = { resolution: g.resolution, originX: g.originX, originY: g.originY, width: g.width, height: g.height, values: g.prob, outside: UNKNOWN_MATCH_PROB, seen: g.logOdds };
  return { coarse, fine };
}
