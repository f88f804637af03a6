/**
 * A finished submap's grid: one byte per cell (0 = unknown, 1..255 = probability), cropped to
 * what was seen, which keeps fr079-sized runs well inside the memory budget. Also the byte →
 * field tables the matchers and the renderer read it through.
 */
import { matchValue, ProbabilityGrid, UNKNOWN_MATCH_PROB } from './probability-grid.js';
import type { GridExtent } from '../../core/types.js';
import type { MatchGrid } from './match-grid.js';

/** Probability levels a byte holds (1 + round(p · 254): 0 stays free for "unknown"). */
const BYTE_LEVELS = 254;
/** Probabilities are clamped into [RENDER_P_MIN, RENDER_P_MAX] before the logit, so p = 0 or 1 renders as a finite log-odds. */
const RENDER_P_MIN = 0.001;
const RENDER_P_MAX = 0.999;

export interface FrozenGrid extends GridExtent {
  /** 0 = unknown, else 1 + round(p · BYTE_LEVELS). */
  data: Uint8Array;
}

/** Byte → matching field value (unknown reads UNKNOWN_MATCH_PROB, like the live grid). */
export const BYTE_TO_MATCH_PROB: Float32Array = (() => {
  const t = new Float32Array(256);
  t[0] = UNKNOWN_MATCH_PROB;
  for (let v = 1; v < 256; v++) t[v] = matchValue((v - 1) / BYTE_LEVELS);
  return t;
})();

/** Byte → log-odds for rendering (NaN = unknown). */
export const BYTE_TO_LOG_ODDS: Float32Array = (() => {
  const t = new Float32Array(256);
  t[0] = NaN;
  for (let v = 1; v < 256; v++) {
    const p = Math.min(RENDER_P_MAX, Math.max(RENDER_P_MIN, (v - 1) / BYTE_LEVELS));
    t[v] = Math.log(p / (1 - p));
  }
  return t;
})();

/** Float field of a frozen grid for Gauss-Newton refinement. */
export function frozenField(f: FrozenGrid): MatchGrid {
  const values = new Float32Array(f.width * f.height);
  const seen = new Float32Array(f.width * f.height);
  for (let i = 0; i < values.length; i++) {
    const v = f.data[i]!;
    values[i] = BYTE_TO_MATCH_PROB[v]!;
    if (v === 0) seen[i] = NaN;
  }
  return { resolution: f.resolution, originX: f.originX, originY: f.originY, width: f.width, height: f.height, values, outside: UNKNOWN_MATCH_PROB, seen };
}

/** Crops a live grid to its observed cells and stores it as bytes. */
export function cropToBytes(g: ProbabilityGrid): FrozenGrid {
  if (g.empty) return { resolution: g.resolution, originX: g.originX, originY: g.originY, width: 0, height: 0, data: new Uint8Array(0) };
  const w = g.maxIx - g.minIx + 1;
  const h = g.maxIy - g.minIy + 1;
  const data = new Uint8Array(w * h);
  for (let y = 0; y < h; y++) {
    const row = (y + g.minIy) * g.width + g.minIx;
    for (let x = 0; x < w; x++) {
      const l = g.logOdds[row + x]!;
      if (l === l) data[y * w + x] = 1 + Math.round(BYTE_LEVELS / (1 + Math.exp(-l)));
    }
  }
  return {
    resolution: g.resolution,
    originX: g.originX + g.minIx * g.resolution,
    originY: g.originY + g.minIy * g.resolution,
    width: w,
    height: h,
    data,
  };
}
