import type { Pose2 } from '../../core/pose.js';
import type { OccupancyGrid } from '../../core/types.js';
import type { MapSegment } from './line-map.js';

/**
 * The line map as an occupancy grid: cells along the segments are occupied (100); cells the
 * beams of keyframe scans crossed before their hit are free (0); the rest unknown (−1). Walls
 * win over free space, so a wall the robot saw once stays drawn.
 *
 * Free space is traced once per keyframe into a persistent layer that grows as the robot
 * explores (planners ask for the grid every step, so nothing is re-traced); the segments, which
 * move as they are refit, are drawn over a copy of that layer on each grid() call.
 */
export interface Keyframe {
  pose: Pose2;
  angleMin: number;
  angleIncrement: number;
  ranges: Float32Array;
}

/** Extra room [m] added around the explored area when the free layer grows (fewer regrows). */
const GROW_MARGIN_M = 4;
/** Free-space tracing samples a beam every this many cells: under one, so no crossed cell is skipped. */
const FREE_STEP_CELLS = 0.7;
/** Walls are drawn by sampling each segment every half cell (no gaps in a diagonal line). */
const WALL_STEP_CELLS = 0.5;
/** ROS OccupancyGrid value of an occupied cell. */
const OCCUPIED = 100;
/** Grids larger than this many cells are coarsened so a building-size map stays a few MB. */
const MAX_CELLS = 16_000_000;

export class LineMapRaster {
  private res: number;
  private originX = 0;
  private originY = 0;
  private width = 0;
  private height = 0;
  /** 1 = seen free. */
  private free = new Uint8Array(0);

  constructor(
    resolutionM: number,
    private readonly maxBeamM: number,
  ) {
    this.res = resolutionM;
  }

  /** Makes the free layer cover [minX, maxX] × [minY, maxY], keeping what it holds. */
  private ensure(minX: number, minY: number, maxX: number, maxY: number): void {
    const r = this.res;
    if (this.width > 0 && minX >= this.originX && minY >= this.originY && maxX < this.originX + this.width * r && maxY < this.originY + this.height * r) return;
    const x0 = this.width > 0 ? Math.min(this.originX, minX - GROW_MARGIN_M) : minX - GROW_MARGIN_M;
    const y0 = this.width > 0 ? Math.min(this.originY, minY - GROW_MARGIN_M) : minY - GROW_MARGIN_M;
    const x1 = this.width > 0 ? Math.max(this.originX + this.width * r, maxX + GROW_MARGIN_M) : maxX + GROW_MARGIN_M;
    const y1 = this.width > 0 ? Math.max(this.originY + this.height * r, maxY + GROW_MARGIN_M) : maxY + GROW_MARGIN_M;
    let nr = r;
    while (Math.ceil((x1 - x0) / nr) * Math.ceil((y1 - y0) / nr) > MAX_CELLS) nr *= 2;
    // Snap the new origin to the old cell lattice so existing cells copy over exactly.
    const ox = this.width > 0 && nr === r ? this.originX - Math.ceil((this.originX - x0) / r) * r : x0;
    const oy = this.width > 0 && nr === r ? this.originY - Math.ceil((this.originY - y0) / r) * r : y0;
    const w = Math.ceil((x1 - ox) / nr) + 1, h = Math.ceil((y1 - oy) / nr) + 1;
    const next = new Uint8Array(w * h);
    for (let iy = 0; iy < this.height; iy++) {
      for (let ix = 0; ix < this.width; ix++) {
        if (!this.free[iy * this.width + ix]) continue;
        const jx = Math.floor((this.originX + (ix + 0.5) * r - ox) / nr), jy = Math.floor((this.originY + (iy + 0.5) * r - oy) / nr);
        next[jy * w + jx] = 1;
      }
    }
    this.res = nr;
    this.originX = ox;
    this.originY = oy;
    this.width = w;
    this.height = h;
    this.free = next;
  }

  /** Traces a keyframe's beams as free space. */
  addKeyframe(k: Keyframe): void {
    const c = Math.cos(k.pose.theta), s = Math.sin(k.pose.theta);
    let reach = 0;
    for (let i = 0; i < k.ranges.length; i++) {
      const r = k.ranges[i]!;
      if (r > 0 && r <= this.maxBeamM && r > reach) reach = r;
    }
    this.ensure(k.pose.x - reach, k.pose.y - reach, k.pose.x + reach, k.pose.y + reach);
    const res = this.res, w = this.width;
    for (let i = 0; i < k.ranges.length; i++) {
      const r = k.ranges[i]!;
      if (!(r > 0) || r > this.maxBeamM) continue;
      const a = k.angleMin + i * k.angleIncrement;
      const dx = c * Math.cos(a) - s * Math.sin(a), dy = s * Math.cos(a) + c * Math.sin(a);
      const stop = r - res;
      for (let t = 0; t < stop; t += res * FREE_STEP_CELLS) {
        const ix = Math.floor((k.pose.x + dx * t - this.originX) / res), iy = Math.floor((k.pose.y + dy * t - this.originY) / res);
        this.free[iy * w + ix] = 1;
      }
    }
  }

  /**
   * The grid: the free layer with the segments drawn over it, on the layer's cells, grown where
   * a segment reaches beyond the layer. It never changes the layer: the grid of a map depends on
   * the keyframes and segments only, not on when grids were asked for before (a replay must not
   * depend on how often a view looked).
   */
  grid(segments: readonly MapSegment[]): OccupancyGrid {
    let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
    for (const s of segments) {
      minX = Math.min(minX, s.x1, s.x2);
      maxX = Math.max(maxX, s.x1, s.x2);
      minY = Math.min(minY, s.y1, s.y2);
      maxY = Math.max(maxY, s.y1, s.y2);
    }
    const res = this.res;
    if (this.width === 0) {
      // No keyframe yet: a window round the segments (or the origin) on cells aligned to 0.
      if (!(minX <= maxX)) {
        minX = minY = -1;
        maxX = maxY = 1;
      }
      const ox = Math.floor(minX / res) * res, oy = Math.floor(minY / res) * res;
      return this.draw(segments, ox, oy, Math.ceil((maxX - ox) / res) + 1, Math.ceil((maxY - oy) / res) + 1);
    }
    // The layer's window, grown by whole cells to take in every segment.
    const gx0 = minX < this.originX ? Math.ceil((this.originX - minX) / res) : 0;
    const gy0 = minY < this.originY ? Math.ceil((this.originY - minY) / res) : 0;
    const gx1 = maxX >= this.originX + this.width * res ? Math.ceil((maxX - (this.originX + this.width * res)) / res) + 1 : 0;
    const gy1 = maxY >= this.originY + this.height * res ? Math.ceil((maxY - (this.originY + this.height * res)) / res) + 1 : 0;
    return this.draw(segments, this.originX - gx0 * res, this.originY - gy0 * res, this.width + gx0 + gx1, this.height + gy0 + gy1, gx0, gy0);
  }

  /** The free layer (placed at cell (dx, dy) of the window) and the segments, on the window's cells. */
  private draw(segments: readonly MapSegment[], originX: number, originY: number, width: number, height: number, dx = 0, dy = 0): OccupancyGrid {
    const res = this.res;
    const data = new Int8Array(width * height).fill(-1);
    for (let iy = 0; iy < this.height; iy++) {
      const row = (iy + dy) * width + dx;
      for (let ix = 0; ix < this.width; ix++) if (this.free[iy * this.width + ix]) data[row + ix] = 0;
    }
    for (const sg of segments) {
      const len = Math.hypot(sg.x2 - sg.x1, sg.y2 - sg.y1);
      const n = Math.max(1, Math.ceil(len / (res * WALL_STEP_CELLS)));
      for (let i = 0; i <= n; i++) {
        const ix = Math.floor((sg.x1 + ((sg.x2 - sg.x1) * i) / n - originX) / res);
        const iy = Math.floor((sg.y1 + ((sg.y2 - sg.y1) * i) / n - originY) / res);
        if (ix >= 0 && iy >= 0 && ix < width && iy < height) data[iy * width + ix] = OCCUPIED;
      }
    }
    return { resolution: res, originX, originY, width, height, data };
  }
}
