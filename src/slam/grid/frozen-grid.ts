/**
 * A finished submap's grid: one byte per cell (0 = unknown, 1..255 = probability), cropped
 * to what was seen, and the tables that read those bytes back for matching and rendering.
 */
import { matchValue, UNKNOWN_MATCH_PROB } from './probability-grid.js';

export interface FrozenGrid {
  resolution: number;
  originX: number;
  originY: number;
  width: number;
  height: number;
  /** 0 = unknown, else 1 + round(p · 254). */
  data: Uint8Array;
}

/** Byte → matching field value (unknown reads like free space). */
export const BYTE_TO_MATCH_PROB: Float32Array = (() => {
  const t = new Float32Array(256);
  t[0] = UNKNOWN_MATCH_PROB;
  for (let v = 1; v < 256; v++) t[v] = matchValue((v - 1) / 254);
  return t;
})();

/** Byte → log-odds for rendering (NaN = unknown). */
export const BYTE_TO_LOG_ODDS: Float32Array = (() => {
  const t = new Float32Array(256);
  t[0] = NaN;
  for (let v = 1; v < 256; v++) {
    const p = Math.min(0.999, Math.max(0.001, (v - 1) / 254));
    t[v] = Math.log(p / (1 - p));
  }
  return t;
})();
