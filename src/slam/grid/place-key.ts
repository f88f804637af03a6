/**
 * Place keys: a summary of a scan that does not depend on the heading it was taken at, after
 * Scan Context's ring key (Kim & Kim, IROS 2018): for each ring of range, the share of angular
 * sectors that hold a return. Scans taken at one place have close keys however the robot was
 * turned; the global loop-closure search (closures.ts) uses them to choose where in the
 * segments not joined yet to look (around the most alike node: each such search costs
 * 0.05–0.35 s), and the search itself still verifies.
 */

import type { Submap } from './submap.js';

/** Ring width [m] and count: returns beyond RINGS · RING_WIDTH do not enter. */
const RING_WIDTH = 0.5;
const RINGS = 24;
/** Angular sectors per ring (10° each). */
const SECTORS = 36;

/** The ring key of points in the robot frame (packed x, y): RINGS shares in [0, 1]. */
export function ringKey(points: Float64Array): Float32Array {
  const occupied = new Uint8Array(RINGS * SECTORS);
  for (let k = 0; k + 1 < points.length; k += 2) {
    const x = points[k]!;
    const y = points[k + 1]!;
    const ring = Math.floor(Math.hypot(x, y) / RING_WIDTH);
    if (!(ring < RINGS)) continue;
    const sector = Math.min(SECTORS - 1, Math.floor(((Math.atan2(y, x) + Math.PI) / (2 * Math.PI)) * SECTORS));
    occupied[ring * SECTORS + sector] = 1;
  }
  const key = new Float32Array(RINGS);
  for (let r = 0; r < RINGS; r++) {
    let n = 0;
    for (let s = 0; s < SECTORS; s++) n += occupied[r * SECTORS + s]!;
    key[r] = n / SECTORS;
  }
  return key;
}

/** How far apart two ring keys are (sum of absolute differences; 0 for the same place). */
export function keyDistance(a: Float32Array, b: Float32Array): number {
  let d = 0;
  for (let i = 0; i < a.length; i++) d += Math.abs(a[i]! - b[i]!);
  return d;
}

/** Of the nodes in `submaps`, the one whose key (`keyOf`) is nearest `key`, with its submap; null when they hold none. */
export function mostAlike(key: Float32Array, submaps: readonly Submap[], keyOf: (node: number) => Float32Array): { submap: Submap; node: number } | null {
  let best: { submap: Submap; node: number } | null = null;
  let bestDistance = Infinity;
  for (const submap of submaps) {
    for (const node of submap.nodes) {
      const d = keyDistance(key, keyOf(node));
      if (d < bestDistance) [best, bestDistance] = [{ submap, node }, d];
    }
  }
  return best;
}
