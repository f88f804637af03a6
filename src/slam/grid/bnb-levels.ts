/**
 * The precomputed grids of branch and bound (branch-and-bound.ts): P_h holds, at each cell, the
 * maximum of the base grid over the 2^h × 2^h block starting there, as bytes, built four cells
 * at a time.
 */
import { BYTE_TO_MATCH_PROB, type FrozenGrid } from './frozen-grid.js';

/** Levels P_0..P_6: a top candidate stands for 64 × 64 cells (3.2 m at 5 cm), most of a closure window. */
export const BNB_DEPTH = 7;
/** Levels are padded left and below by this many cells, so blocks starting off the grid still have a bound. */
export const PAD = (1 << (BNB_DEPTH - 1)) - 1;
/** The precomputed levels hold match probabilities scaled to a byte, 0..LEVEL_SCALE. */
export const LEVEL_SCALE = 255;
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
