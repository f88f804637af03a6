/**
 * Branch-and-bound correlative scan matching over a large window (Hess et al. 2016, §V.C,
 * Cartographer's FastCorrelativeScanMatcher2D). Precomputed grids P_h hold, at each cell, the
 * maximum of the base grid over the 2^h × 2^h block starting there, so a candidate standing
 * for 2^h × 2^h translations is bounded by one lookup per point. The search is exact: it
 * returns the same best pose an exhaustive search at full resolution would.
 */
import type { Pose2 } from '../../core/pose.js';
import { BYTE_TO_MATCH_PROB, type FrozenGrid } from './frozen-grid.js';
import type { SearchWindow } from './match-grid.js';

/** Levels P_0..P_6: a top candidate stands for 64 × 64 cells (3.2 m at 5 cm), most of a closure window. */
export const BNB_DEPTH = 7;
/** Range [m] used to size the angular step (farther points may move more than a cell). */
const MAX_STEP_RANGE = 8;
/** Levels are padded left and below by this many cells, so blocks starting off the grid still have a bound. */
const PAD = (1 << (BNB_DEPTH - 1)) - 1;
/** The precomputed levels hold match probabilities scaled to a byte, 0..LEVEL_SCALE. */
const LEVEL_SCALE = 255;
/** A frozen byte's level-0 value; unknown cells (byte 0) score 0: a closure must land on seen structure. */
const BYTE_TO_LEVEL = Uint8Array.from({ length: 256 }, (_, v) => (v === 0 ? 0 : Math.round(BYTE_TO_MATCH_PROB[v]! * LEVEL_SCALE)));

/** Per byte lane, the larger of two words of four unsigned bytes (no lane borrows from the next). */
function max4(a: number, b: number): number {
  // Top bit of each lane: a's low seven bits ≥ b's, then a ≥ b with the top bits compared too.
  const low = ((a | 0x80808080) - (b & 0x7f7f7f7f)) & 0x80808080;
  const ge = ((a & ~b) | (~(a ^ b) & low)) & 0x80808080;
  const mask = (ge >>> 7) * 0xff;
  return ((a & mask) | (b & ~mask)) >>> 0;
}

/**
 * out[x] = max(src[x], src[x + s]) per byte along each row of `words` words, bytes past the row's
 * end counting 0. The bytes s ahead of a word are the word shifted down by s bytes, filled from the
 * next (little-endian: a lower address is a lower byte).
 */
function maxAlongRows(src: Uint32Array, out: Uint32Array, words: number, rows: number, s: number): void {
  const ws = s >> 2;
  const bits = (s & 3) * 8;
  // Words whose bytes ahead all lie in the row, then the row's last words.
  const full = Math.max(0, words - ws - (bits === 0 ? 0 : 1));
  for (let y = 0; y < rows; y++) {
    const r = y * words;
    if (bits === 0) for (let j = r, end = r + full; j < end; j++) out[j] = max4(src[j]!, src[j + ws]!);
    else for (let j = r, end = r + full; j < end; j++) out[j] = max4(src[j]!, (src[j + ws]! >>> bits) | (src[j + ws + 1]! << (32 - bits)));
    for (let j = full; j < words; j++) {
      const lo = j + ws < words ? src[r + j + ws]! : 0;
      out[r + j] = max4(src[r + j]!, bits === 0 ? lo : lo >>> bits);
    }
  }
}

let scratch = new Uint32Array(0);
/** A reused buffer of at least n words (the row maxima of one level, overwritten by the next). */
function scratchWords(n: number): Uint32Array {
  if (scratch.length < n) scratch = new Uint32Array(n);
  return scratch;
}

/** The level builds assume a lower address holds the lower byte of a word. */
if (new Uint8Array(new Uint32Array([1]).buffer)[0] !== 1) throw new Error('branch-and-bound: needs a little-endian platform');

export class Precomputation {
  readonly width: number;
  readonly height: number;
  readonly stride: number;
  readonly originX: number;
  readonly originY: number;
  readonly resolution: number;
  /** levels[h][(y + PAD)·stride + x + PAD] = max over [x, x+2^h) × [y, y+2^h) of the base, 0..255. */
  readonly levels: Uint8Array[];

  constructor(f: FrozenGrid) {
    this.width = f.width;
    this.height = f.height;
    this.originX = f.originX;
    this.originY = f.originY;
    this.resolution = f.resolution;
    // Rows of whole 32-bit words, so the levels are built four cells at a time (the columns past
    // width + PAD stay 0, as cells past the row's end counted before).
    const stride = (f.width + PAD + 4) & ~3;
    const rows = f.height + PAD + 1;
    this.stride = stride;
    const cells = stride * rows;
    // One buffer for all levels: seven allocations of a submap's size each were a build's slowest part.
    const buffer = new ArrayBuffer(cells * BNB_DEPTH);
    const base = new Uint8Array(buffer, 0, cells);
    for (let y = 0; y < f.height; y++) {
      const src = f.data.subarray(y * f.width, (y + 1) * f.width);
      const dst = (y + PAD) * stride + PAD;
      for (let x = 0; x < f.width; x++) base[dst + x] = BYTE_TO_LEVEL[src[x]!]!;
    }
    this.levels = [base];
    const words = stride >> 2;
    const across = scratchWords(words * rows);
    for (let h = 1; h < BNB_DEPTH; h++) {
      const prev = new Uint32Array(buffer, (h - 1) * cells, words * rows);
      const next = new Uint32Array(buffer, h * cells, words * rows);
      const s = 1 << (h - 1);
      // Max of the block's two halves along x, then along y (the part of a block past the edge counts nothing).
      maxAlongRows(prev, across, words, rows, s);
      for (let y = 0; y < rows; y++) {
        const r = y * words;
        if (y + s >= rows) {
          next.set(across.subarray(r, r + words), r);
          continue;
        }
        const r2 = r + s * words;
        for (let j = 0; j < words; j++) next[r + j] = max4(across[r + j]!, across[r2 + j]!);
      }
      this.levels.push(new Uint8Array(buffer, h * cells, cells));
    }
  }

  memoryBytes(): number {
    return this.levels.reduce((a, l) => a + l.byteLength, 0);
  }
}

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

/** Upper bound (exact at level 0) of the mean probability of a candidate at angle index a, offset (ox, oy) cells. */
function candidateScore(pc: Precomputation, lat: Lattice, level: number, a: number, ox: number, oy: number): number {
  const L = pc.levels[level]!;
  const { n, cells, inner, edge } = lat;
  const stride = pc.stride;
  const w = pc.width;
  const h = pc.height;
  let sum = 0;
  const shift = oy * stride + ox;
  for (let i = a * n, end = i + lat.innerCount[a]!; i < end; i++) sum += L[inner[i]! + shift]!;
  for (let i = a * n, end = i + lat.edgeCount[a]!; i < end; i++) {
    const k = edge[i]!;
    const x = cells[(a * n + k) * 2]! + ox;
    const y = cells[(a * n + k) * 2 + 1]! + oy;
    if (x < -PAD || y < -PAD || x >= w || y >= h) continue;
    sum += L[(y + PAD) * stride + x + PAD]!;
  }
  return sum / (LEVEL_SCALE * n);
}

/**
 * The bounds of a block's four children at once (offsets (ox, oy) + {0, half}², all within the
 * window): the same sums as four candidateScore calls, but each point's cell is found once and
 * its four lookups mostly share cache lines, where the search spends its time waiting on memory.
 * out[k] for child k = (dy ? 2 : 0) + (dx ? 1 : 0).
 */
function childScores(pc: Precomputation, lat: Lattice, level: number, a: number, ox: number, oy: number, half: number, out: Float64Array): void {
  const L = pc.levels[level]!;
  const { n, cells, inner, edge } = lat;
  const stride = pc.stride;
  const w = pc.width;
  const h = pc.height;
  let s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  const shift = oy * stride + ox;
  const up = half * stride;
  for (let i = a * n, end = i + lat.innerCount[a]!; i < end; i++) {
    const k = inner[i]! + shift;
    s0 += L[k]!;
    s1 += L[k + half]!;
    s2 += L[k + up]!;
    s3 += L[k + up + half]!;
  }
  for (let i = a * n, end = i + lat.edgeCount[a]!; i < end; i++) {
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

/** Top-level candidates (2^top × 2^top translations each) for every angle, best first. */
function topCandidates(pc: Precomputation, lat: Lattice, top: number): Candidate[] {
  const topSize = 1 << top;
  const { wCells } = lat;
  const out: Candidate[] = [];
  for (let a = 0; a <= 2 * lat.nAng; a++) {
    for (let oy = -wCells; oy <= wCells; oy += topSize) {
      for (let ox = -wCells; ox <= wCells; ox += topSize) {
        out.push({ a, ox, oy, score: candidateScore(pc, lat, top, a, ox, oy) });
      }
    }
  }
  return out.sort((p, q) => q.score - p.score);
}

/** A block's children (at most four), best first; equal scores keep their order (a stable sort). */
class Children {
  n = 0;
  readonly score = new Float64Array(4);
  readonly ox = new Int32Array(4);
  readonly oy = new Int32Array(4);

  add(ox: number, oy: number, score: number): void {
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
 * Finds the pose in [center ± window.linear] × [θ ± window.angular] that maximises the mean
 * probability under the points (robot frame, packed). Returns null unless some candidate
 * beats minScore.
 */
export function branchAndBound(pc: Precomputation, pts: Float64Array, center: Pose2, o: BranchAndBoundOptions): BnbResult | null {
  const { minScore, exclude, excludeDisc: disc } = o;
  if (pts.length >> 1 === 0 || pc.width === 0) return null;
  const lat = lattice(pc, pts, center, o.window);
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
    if (all) childScores(pc, lat, level - 1, a, ox0, oy0, half, four);
    k.n = 0;
    for (let dy = 0; dy <= half; dy += half) {
      const oy = oy0 + dy;
      if (oy > wCells) continue;
      for (let dx = 0; dx <= half; dx += half) {
        const ox = ox0 + dx;
        if (ox <= wCells) k.add(ox, oy, all ? four[(dy ? 2 : 0) + (dx ? 1 : 0)]! : candidateScore(pc, lat, level - 1, a, ox, oy));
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
  for (const cd of topCandidates(pc, lat, top)) {
    if (cd.score <= bestScore) break;
    expand(cd.a, cd.ox, cd.oy, top);
  }
  if (!best) return null;
  return { pose: leafPose(best), score: bestScore };
}
