/**
 * Branch-and-bound correlative scan matching over a large window (Hess et al. 2016, §V.C,
 * Cartographer's FastCorrelativeScanMatcher2D). Precomputed grids P_h hold, at each cell, the
 * maximum of the base grid over the 2^h × 2^h block starting there, so a candidate standing
 * for 2^h × 2^h translations is bounded by one lookup per point. The search is exact: it
 * returns the same best pose an exhaustive search at full resolution would.
 */
import type { Pose2 } from '../../core/pose.js';
import { BNB_DEPTH, LEVEL_SCALE, PAD, Precomputation } from './bnb-levels.js';
import type { SearchWindow } from './match-grid.js';

export { BNB_DEPTH, Precomputation };

/** Range [m] used to size the angular step (farther points may move more than a cell). */
const MAX_STEP_RANGE = 8;

export interface BnbResult {
  pose: Pose2;
  score: number;
}

interface Candidate {
  a: number;
  ox: number;
  oy: number;
  score: number;
}

export interface BranchAndBoundOptions {
  /** Search half-widths around the centre. */
  window: SearchWindow;
  /** Only a pose scoring above this (mean probability, unknown = 0) is returned. */
  minScore: number;
  /** Skips leaf poses (x, y, θ) for which it returns true. */
  exclude?: (x: number, y: number, theta: number) => boolean;
  /**
   * Skips leaf poses within r [m] of (x, y), and leaves whole blocks of translations inside that
   * disc unexplored: how a second peak is looked for away from the first, whose neighbourhood
   * scores almost as well at every level and would otherwise be searched to the last leaf.
   */
  excludeDisc?: { x: number; y: number; r: number };
}

/** A search's candidate lattice: every point's cell for every angle, at zero offset. */
interface Lattice {
  /** Points. */
  n: number;
  /** Angular step [rad] and steps either side of the centre. */
  dTheta: number;
  nAng: number;
  /** Translation half-window [cells]. */
  wCells: number;
  /** cells[(a·n + k)·2 + {0, 1}]: cell of point k at angle index a. */
  cells: Int32Array;
  /**
   * Per angle, the points that stay on the padded levels at every offset of the window, as
   * indices into a level at zero offset (inner[a·n .. a·n + innerCount[a])): their lookups need
   * no bounds check. The others (edge, same layout) are checked; points off the grid at every
   * offset are left out (they score 0 anyway).
   */
  inner: Int32Array;
  innerCount: Int32Array;
  edge: Int32Array;
  edgeCount: Int32Array;
}

function lattice(pc: Precomputation, pts: Float64Array, center: Pose2, window: SearchWindow): Lattice {
  const n = pts.length >> 1;
  let maxR = 0;
  for (let k = 0; k < n; k++) maxR = Math.max(maxR, Math.hypot(pts[2 * k]!, pts[2 * k + 1]!));
  // Few far points should not force a tiny angular step: Gauss-Newton refines the angle anyway.
  maxR = Math.min(maxR, MAX_STEP_RANGE);
  const res = pc.resolution;
  // Angular step so the farthest point moves at most one cell (Cartographer).
  const dTheta = maxR > res ? Math.acos(Math.max(-1, 1 - (res * res) / (2 * maxR * maxR))) : window.angular;
  const nAng = Math.max(0, Math.ceil(window.angular / dTheta));
  const wCells = Math.max(0, Math.ceil(window.linear / res));
  const numA = 2 * nAng + 1;
  const cells = new Int32Array(numA * n * 2);
  const inv = 1 / res;
  for (let a = 0; a < numA; a++) {
    const th = center.theta + (a - nAng) * dTheta;
    const c = Math.cos(th);
    const s = Math.sin(th);
    for (let k = 0; k < n; k++) {
      const px = pts[2 * k]!;
      const py = pts[2 * k + 1]!;
      cells[(a * n + k) * 2] = Math.floor((center.x + c * px - s * py - pc.originX) * inv);
      cells[(a * n + k) * 2 + 1] = Math.floor((center.y + s * px + c * py - pc.originY) * inv);
    }
  }
  // Which points need a bounds check: a lookup is valid for x in [−PAD, width) (likewise y). A
  // point off the grid at every offset scores 0 at every leaf, so it is left out of the bounds too.
  const inner = new Int32Array(numA * n);
  const innerCount = new Int32Array(numA);
  const edge = new Int32Array(numA * n);
  const edgeCount = new Int32Array(numA);
  const { width: gw, height: gh, stride } = pc;
  for (let a = 0; a < numA; a++) {
    let ni = 0, ne = 0;
    for (let k = 0; k < n; k++) {
      const x = cells[(a * n + k) * 2]!, y = cells[(a * n + k) * 2 + 1]!;
      if (x + wCells < 0 || y + wCells < 0 || x - wCells >= gw || y - wCells >= gh) continue;
      if (x - wCells >= -PAD && y - wCells >= -PAD && x + wCells < gw && y + wCells < gh) inner[a * n + ni++] = (y + PAD) * stride + x + PAD;
      else edge[a * n + ne++] = k;
    }
    innerCount[a] = ni;
    edgeCount[a] = ne;
  }
  return { n, dTheta, nAng, wCells, cells, inner, innerCount, edge, edgeCount };
}

/**
 * The points a block's lookups read, at one angle (a): `inner` ones (level indices at zero offset,
 * inner[innerFrom..innerTo)) stay on the padded levels at every offset of the block, so they need
 * no bounds check; `edge` ones (point indices) are checked. A point off the levels at every
 * offset is in neither (it scores 0).
 */
interface PointLists {
  a: number;
  inner: Int32Array;
  innerFrom: number;
  innerTo: number;
  edge: Int32Array;
  edgeFrom: number;
  edgeTo: number;
}

/** The lattice's lists for angle a: good for every offset of the window. */
function windowLists(lat: Lattice, a: number): PointLists {
  const { n } = lat;
  return { a, inner: lat.inner, innerFrom: a * n, innerTo: a * n + lat.innerCount[a]!, edge: lat.edge, edgeFrom: a * n, edgeTo: a * n + lat.edgeCount[a]! };
}

/**
 * Fills `out` with the lists for the offsets [ox0, ox1] × [oy0, oy1] at angle a: a top candidate's
 * block, a third or less of a wide window, so many points the window's lists check (near the
 * submap's edge, or off it for the block) need no check or no lookup at all there.
 */
function blockLists(pc: Precomputation, lat: Lattice, a: number, ox0: number, oy0: number, ox1: number, oy1: number, out: PointLists): void {
  const { n, cells, wCells } = lat;
  const { width: w, height: h, stride } = pc;
  let ni = 0, ne = 0;
  for (let k = 0; k < n; k++) {
    const x = cells[(a * n + k) * 2]!, y = cells[(a * n + k) * 2 + 1]!;
    // The points the lattice left out of the window's lists stay out (see lattice).
    if (x + wCells < 0 || y + wCells < 0 || x - wCells >= w || y - wCells >= h) continue;
    if (x + ox1 < -PAD || y + oy1 < -PAD || x + ox0 >= w || y + oy0 >= h) continue;
    if (x + ox0 >= -PAD && y + oy0 >= -PAD && x + ox1 < w && y + oy1 < h) out.inner[ni++] = (y + PAD) * stride + x + PAD;
    else out.edge[ne++] = k;
  }
  out.a = a;
  out.innerFrom = 0;
  out.innerTo = ni;
  out.edgeFrom = 0;
  out.edgeTo = ne;
}

/** Upper bound (exact at level 0) of the mean probability of a candidate at offset (ox, oy) cells. */
function candidateScore(pc: Precomputation, lat: Lattice, pl: PointLists, level: number, ox: number, oy: number): number {
  return candidateSum(pc, lat, pl, level, ox, oy) / (LEVEL_SCALE * lat.n);
}

/** The candidate's sum of level values under its points (a whole number: the same in any order). */
function candidateSum(pc: Precomputation, lat: Lattice, pl: PointLists, level: number, ox: number, oy: number): number {
  const L = pc.levels[level]!;
  const { n, cells } = lat;
  const { a, inner, edge } = pl;
  const stride = pc.stride;
  const w = pc.width;
  const h = pc.height;
  let sum = 0;
  const shift = oy * stride + ox;
  for (let i = pl.innerFrom; i < pl.innerTo; i++) sum += L[inner[i]! + shift]!;
  for (let i = pl.edgeFrom; i < pl.edgeTo; i++) {
    const k = edge[i]!;
    const x = cells[(a * n + k) * 2]! + ox;
    const y = cells[(a * n + k) * 2 + 1]! + oy;
    if (x < -PAD || y < -PAD || x >= w || y >= h) continue;
    sum += L[(y + PAD) * stride + x + PAD]!;
  }
  return sum;
}

/**
 * The bounds of a block's four children at once (offsets (ox, oy) + {0, half}², all within the
 * window): the same sums as four candidateScore calls, but each point's cell is found once and
 * its four lookups mostly share cache lines, where the search spends its time waiting on memory.
 * out[k] for child k = (dy ? 2 : 0) + (dx ? 1 : 0).
 */
function childScores(pc: Precomputation, lat: Lattice, pl: PointLists, level: number, ox: number, oy: number, half: number, out: Float64Array): void {
  const L = pc.levels[level]!;
  const { n, cells } = lat;
  const { a, inner, edge } = pl;
  const stride = pc.stride;
  const w = pc.width;
  const h = pc.height;
  let s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  const shift = oy * stride + ox;
  const up = half * stride;
  for (let i = pl.innerFrom; i < pl.innerTo; i++) {
    const k = inner[i]! + shift;
    s0 += L[k]!;
    s1 += L[k + half]!;
    s2 += L[k + up]!;
    s3 += L[k + up + half]!;
  }
  for (let i = pl.edgeFrom; i < pl.edgeTo; i++) {
    const k = edge[i]!;
    const x = cells[(a * n + k) * 2]! + ox;
    const y = cells[(a * n + k) * 2 + 1]! + oy;
    const inX0 = x >= -PAD && x < w, inX1 = x + half >= -PAD && x + half < w;
    if (y >= -PAD && y < h) {
      const row = (y + PAD) * stride + PAD;
      if (inX0) s0 += L[row + x]!;
      if (inX1) s1 += L[row + x + half]!;
    }
    if (y + half >= -PAD && y + half < h) {
      const row = (y + half + PAD) * stride + PAD;
      if (inX0) s2 += L[row + x]!;
      if (inX1) s3 += L[row + x + half]!;
    }
  }
  const total = LEVEL_SCALE * n;
  out[0] = s0 / total;
  out[1] = s1 / total;
  out[2] = s2 / total;
  out[3] = s3 / total;
}

/** Top-level candidates (2^top × 2^top translations each) for every angle. */
interface TopCandidates {
  count: number;
  a: Int32Array;
  ox: Int32Array;
  oy: Int32Array;
  score: Float64Array;
}

/**
 * The top-level candidates, best first, equal scores in the order made (as a stable sort would
 * leave them): sorted as whole numbers, (most − sum) · count + index, with no comparator to call.
 * An any-heading search has some 9,000 of them; sorting them as objects took a tenth of the CPU
 * of a long-range log's kidnap run.
 */
function topCandidates(pc: Precomputation, lat: Lattice, top: number): TopCandidates {
  const topSize = 1 << top;
  const { wCells, n } = lat;
  const perSide = Math.floor((2 * wCells) / topSize) + 1;
  const count = (2 * lat.nAng + 1) * perSide * perSide;
  const keys = new Float64Array(count);
  const most = LEVEL_SCALE * n;
  let i = 0;
  for (let a = 0; a <= 2 * lat.nAng; a++) {
    const pl = windowLists(lat, a);
    for (let oy = -wCells; oy <= wCells; oy += topSize) {
      for (let ox = -wCells; ox <= wCells; ox += topSize) {
        keys[i] = (most - candidateSum(pc, lat, pl, top, ox, oy)) * count + i;
        i++;
      }
    }
  }
  keys.sort();
  const out: TopCandidates = { count, a: new Int32Array(count), ox: new Int32Array(count), oy: new Int32Array(count), score: new Float64Array(count) };
  for (let q = 0; q < count; q++) {
    const k = keys[q]! % count;
    const o = k % (perSide * perSide);
    out.a[q] = (k - o) / (perSide * perSide);
    out.ox[q] = -wCells + (o % perSide) * topSize;
    out.oy[q] = -wCells + Math.floor(o / perSide) * topSize;
    out.score[q] = (most - (keys[q]! - k) / count) / most;
  }
  return out;
}

/** A block's children (at most four), best first; equal scores keep their order (a stable sort). */
class Children {
  n = 0;
  readonly score = new Float64Array(4);
  readonly ox = new Int32Array(4);
  readonly oy = new Int32Array(4);

  /** Adds the child at (ox, oy) scoring scores[q] (read here: a number passed to a call left un-inlined is boxed on the heap). */
  add(ox: number, oy: number, scores: Float64Array, q: number): void {
    const score = scores[q]!;
    let j = this.n++;
    while (j > 0 && this.score[j - 1]! < score) {
      this.score[j] = this.score[j - 1]!;
      this.ox[j] = this.ox[j - 1]!;
      this.oy[j] = this.oy[j - 1]!;
      j--;
    }
    this.score[j] = score;
    this.ox[j] = ox;
    this.oy[j] = oy;
  }
}

/**
 * What a search with these points, centre and window starts from, whatever its minimum score and
 * exclusions: the lattice and the sorted top candidates. A check for a second peak searches again
 * with the first one's neighbourhood left out, and reuses them (searchPrepared).
 */
export interface PreparedSearch {
  pc: Precomputation;
  center: Pose2;
  lat: Lattice;
  tops: TopCandidates;
}

/** The search's lattice and top candidates; null when there is nothing to search (no points, an empty grid). */
export function prepareSearch(pc: Precomputation, pts: Float64Array, center: Pose2, window: SearchWindow): PreparedSearch | null {
  if (pts.length >> 1 === 0 || pc.width === 0) return null;
  const lat = lattice(pc, pts, center, window);
  return { pc, center, lat, tops: topCandidates(pc, lat, BNB_DEPTH - 1) };
}

/**
 * Finds the pose in [center ± window.linear] × [θ ± window.angular] that maximises the mean
 * probability under the points (robot frame, packed). Returns null unless some candidate
 * beats minScore (o.window is the window searched; searchPrepared searches a prepared one).
 */
export function branchAndBound(pc: Precomputation, pts: Float64Array, center: Pose2, o: BranchAndBoundOptions): BnbResult | null {
  const prepared = prepareSearch(pc, pts, center, o.window);
  return prepared ? searchPrepared(prepared, o) : null;
}

/** branchAndBound over a prepared search (its window; o.window is not read). */
export function searchPrepared(prepared: PreparedSearch, o: Omit<BranchAndBoundOptions, 'window'>): BnbResult | null {
  const { pc, center, lat, tops } = prepared;
  const { minScore, exclude, excludeDisc: disc } = o;
  const { wCells } = lat;
  const res = pc.resolution;
  const leafPose = (cd: Candidate): Pose2 => ({
    x: center.x + cd.ox * res,
    y: center.y + cd.oy * res,
    theta: center.theta + (cd.a - lat.nAng) * lat.dTheta,
  });
  const inDisc = (x: number, y: number): boolean => Math.hypot(x - disc!.x, y - disc!.y) < disc!.r;
  // Every translation of the block (2^level offsets from ox, oy, within the window) is in the disc: its four corners are.
  const blockInDisc = (ox: number, oy: number, level: number): boolean => {
    const x0 = center.x + ox * res, x1 = center.x + Math.min(wCells, ox + (1 << level) - 1) * res;
    const y0 = center.y + oy * res, y1 = center.y + Math.min(wCells, oy + (1 << level) - 1) * res;
    return inDisc(x0, y0) && inDisc(x1, y0) && inDisc(x0, y1) && inDisc(x1, y1);
  };
  let best: Candidate | null = null;
  let bestScore = minScore;
  const four = new Float64Array(4);
  // The points of the top candidate being searched (its block's lists; every block below it is inside).
  const block: PointLists = { a: 0, inner: new Int32Array(lat.n), innerFrom: 0, innerTo: 0, edge: new Int32Array(lat.n), edgeFrom: 0, edgeTo: 0 };
  // Each level's children, in typed arrays: the search visits millions of blocks at any heading,
  // and an object and an array per block kept the collector busy.
  const kids = Array.from({ length: BNB_DEPTH }, () => new Children());
  /** A leaf beating the best: taken unless excluded; true when taken (its siblings score no more). */
  const leaf = (a: number, ox: number, oy: number, score: number): boolean => {
    const cd = { a, ox, oy, score };
    const p = leafPose(cd);
    if (exclude?.(p.x, p.y, p.theta) || (disc && inDisc(p.x, p.y))) return false;
    best = cd;
    bestScore = score;
    return true;
  };
  // Depth first, best child first; a subtree is pruned once its bound cannot beat the best leaf.
  const expand = (a: number, ox0: number, oy0: number, level: number): void => {
    if (disc && blockInDisc(ox0, oy0, level)) return;
    const half = 1 << (level - 1);
    const k = kids[level - 1]!;
    const all = ox0 + half <= wCells && oy0 + half <= wCells;
    if (all) childScores(pc, lat, block, level - 1, ox0, oy0, half, four);
    k.n = 0;
    for (let dy = 0; dy <= half; dy += half) {
      const oy = oy0 + dy;
      if (oy > wCells) continue;
      for (let dx = 0; dx <= half; dx += half) {
        const ox = ox0 + dx;
        if (ox > wCells) continue;
        const q = (dy ? 2 : 0) + (dx ? 1 : 0);
        if (!all) four[q] = candidateScore(pc, lat, block, level - 1, ox, oy);
        k.add(ox, oy, four, q);
      }
    }
    for (let i = 0; i < k.n; i++) {
      const score = k.score[i]!;
      if (score <= bestScore) break;
      if (level === 1) {
        if (leaf(a, k.ox[i]!, k.oy[i]!, score)) break;
      } else expand(a, k.ox[i]!, k.oy[i]!, level - 1);
    }
  };
  const top = BNB_DEPTH - 1;
  for (let q = 0; q < tops.count; q++) {
    if (tops.score[q]! <= bestScore) break;
    const a = tops.a[q]!, ox = tops.ox[q]!, oy = tops.oy[q]!;
    blockLists(pc, lat, a, ox, oy, Math.min(wCells, ox + (1 << top) - 1), Math.min(wCells, oy + (1 << top) - 1), block);
    expand(a, ox, oy, top);
  }
  if (!best) return null;
  return { pose: leafPose(best), score: bestScore };
}
