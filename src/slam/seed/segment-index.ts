import { pointSegmentDistanceSq } from '../../core/segment.js';
import type { MapSegment } from './line-map.js';

/**
 * A bucket grid over the map segments so that nearest-segment queries and ray casts touch only
 * the segments near a point, not the whole map. Each cell lists every segment passing within
 * `reachM` of it; a query then reads one cell. Rebuilt when the map changes (cheap: a few
 * thousand cells for a building).
 */
/** Bucket key packing: cell indices shifted by KEY_OFFSET into [0, KEY_SPAN). */
const KEY_OFFSET = 32768;
const KEY_SPAN = 65536;
/** The per-segment mark array grows to twice the segments plus this, so a growing map rarely reallocates. */
const MARK_SLACK = 16;
/** Rays walk the buckets in half-bucket steps, so no bucket they cross is skipped. */
const RAY_STEP_CELLS = 0.5;

export class SegmentIndex {
  private cells = new Map<number, number[]>();
  private segs: MapSegment[] = [];
  private mark = new Uint32Array(0);
  private stamp = 0;

  constructor(
    readonly cellM: number,
    readonly reachM: number,
  ) {}

  /** One number per bucket: indices within ±KEY_OFFSET buckets of the origin (±33 km at the default 1 m). */
  private key(ix: number, iy: number): number {
    return (ix + KEY_OFFSET) * KEY_SPAN + (iy + KEY_OFFSET);
  }

  rebuild(segments: readonly MapSegment[]): void {
    this.cells.clear();
    this.segs = segments.slice();
    if (this.mark.length < segments.length) this.mark = new Uint32Array(segments.length * 2 + MARK_SLACK);
    const c = this.cellM;
    const reach = this.reachM + c * Math.SQRT1_2;
    const reach2 = reach * reach;
    for (let k = 0; k < segments.length; k++) {
      const s = segments[k]!;
      const x0 = Math.floor((Math.min(s.x1, s.x2) - this.reachM) / c), x1 = Math.floor((Math.max(s.x1, s.x2) + this.reachM) / c);
      const y0 = Math.floor((Math.min(s.y1, s.y2) - this.reachM) / c), y1 = Math.floor((Math.max(s.y1, s.y2) + this.reachM) / c);
      for (let ix = x0; ix <= x1; ix++) {
        for (let iy = y0; iy <= y1; iy++) {
          if (pointSegmentDistanceSq((ix + 0.5) * c, (iy + 0.5) * c, s.x1, s.y1, s.x2, s.y2) > reach2) continue;
          const key = this.key(ix, iy);
          let list = this.cells.get(key);
          if (!list) this.cells.set(key, (list = []));
          list.push(k);
        }
      }
    }
  }

  /** Indices (into the rebuilt segment list) of segments that may lie within reachM of (x, y). */
  near(x: number, y: number): readonly number[] {
    return this.cells.get(this.key(Math.floor(x / this.cellM), Math.floor(y / this.cellM))) ?? EMPTY;
  }

  segment(k: number): MapSegment {
    return this.segs[k]!;
  }

  /**
   * First hit of the ray from (ox, oy) along unit (dx, dy) within maxRange: distance and segment
   * index, or null. Walks the cells along the ray (half-cell steps) and tests their segments once.
   */
  raycast(ox: number, oy: number, dx: number, dy: number, maxRange: number): { t: number; k: number } | null {
    this.stamp++;
    if (this.stamp === 0xffffffff) {
      this.mark.fill(0);
      this.stamp = 1;
    }
    let bestT = Infinity;
    let bestK = -1;
    const step = this.cellM * RAY_STEP_CELLS;
    for (let d = 0; d <= maxRange + step; d += step) {
      if (d > bestT + this.cellM) break;
      const list = this.near(ox + dx * d, oy + dy * d);
      for (const k of list) {
        if (this.mark[k] === this.stamp) continue;
        this.mark[k] = this.stamp;
        const s = this.segs[k]!;
        const t = rayHit(ox, oy, dx, dy, s);
        if (t < bestT) {
          bestT = t;
          bestK = k;
        }
      }
    }
    return bestK >= 0 && bestT <= maxRange ? { t: bestT, k: bestK } : null;
  }
}

const EMPTY: readonly number[] = Object.freeze([]);

function rayHit(ox: number, oy: number, dx: number, dy: number, s: MapSegment): number {
  const sx = s.x2 - s.x1, sy = s.y2 - s.y1;
  const den = dx * sy - dy * sx;
  if (den === 0) return Infinity;
  const qx = s.x1 - ox, qy = s.y1 - oy;
  const t = (qx * sy - qy * sx) / den;
  const u = (qx * dy - qy * dx) / den;
  return t >= 0 && u >= 0 && u <= 1 ? t : Infinity;
}
