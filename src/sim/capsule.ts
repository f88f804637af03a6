/** Where a moving disc first touches a wall: the capsule (Minkowski sum) of a segment and a disc. */
import { pointSegmentDistanceSq } from '../core/segment.js';

/**
 * Smallest s ≥ 0 at which the moving point o + s·d comes within r of the segment
 * (x1, y1)–(x2, y2), i.e. enters the capsule around it; Infinity if never.
 * d need not be unit length. A start already inside the capsule returns 0.
 */
export function capsuleEntry(
  ox: number,
  oy: number,
  dx: number,
  dy: number,
  r: number,
  x1: number,
  y1: number,
  x2: number,
  y2: number,
): number {
  const r2 = r * r;
  if (pointSegmentDistanceSq(ox, oy, x1, y1, x2, y2) < r2) return 0;
  let best = Infinity;
  const dd = dx * dx + dy * dy;
  if (dd === 0) return best;
  // The two end-point discs.
  for (let k = 0; k < 2; k++) {
    const cx = k === 0 ? x1 : x2;
    const cy = k === 0 ? y1 : y2;
    const fx = ox - cx;
    const fy = oy - cy;
    const b = fx * dx + fy * dy;
    const c = fx * fx + fy * fy - r2;
    const disc = b * b - dd * c;
    if (disc >= 0 && b < 0) {
      const s = (-b - Math.sqrt(disc)) / dd;
      if (s >= 0 && s < best) best = s;
    }
  }
  // The two sides: lines parallel to the segment at distance r.
  const sx = x2 - x1;
  const sy = y2 - y1;
  const len = Math.hypot(sx, sy);
  if (len > 0) {
    const nx = -sy / len;
    const ny = sx / len;
    const dist0 = (ox - x1) * nx + (oy - y1) * ny; // signed distance of the start to the line
    const vel = dx * nx + dy * ny;
    if (vel !== 0) {
      const target = dist0 > 0 ? r : -r;
      const s = (target - dist0) / vel;
      if (s >= 0 && s < best) {
        const along = ((ox + s * dx - x1) * sx + (oy + s * dy - y1) * sy) / (len * len);
        if (along >= 0 && along <= 1) best = s;
      }
    }
  }
  return best;
}
