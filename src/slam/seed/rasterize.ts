import type { Pose2 } from '../../core/pose.js';
import type { OccupancyGrid } from '../../core/types.js';
import type { MapSegment } from './line-map.js';

/**
 * The line map as an occupancy grid: cells along the segments are occupied (100); when keyframe
 * scans are given, cells their beams cross before the hit are free (0); the rest unknown (−1).
 * Walls win over free space, so a wall the robot saw once stays drawn.
 */
export interface Keyframe {
  pose: Pose2;
  angleMin: number;
  angleIncrement: number;
  ranges: Float32Array;
}

/** Grids larger than this many cells are coarsened so a building-size map stays a few MB. */
const MAX_CELLS = 16_000_000;

export function rasterizeLineMap(segments: readonly MapSegment[], keyframes: readonly Keyframe[], resolutionM: number, maxBeamM = 15): OccupancyGrid {
  let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
  const grow = (x: number, y: number): void => {
    if (x < minX) minX = x;
    if (x > maxX) maxX = x;
    if (y < minY) minY = y;
    if (y > maxY) maxY = y;
  };
  for (const s of segments) {
    grow(s.x1, s.y1);
    grow(s.x2, s.y2);
  }
  for (const k of keyframes) grow(k.pose.x, k.pose.y);
  if (minX > maxX) {
    minX = minY = -1;
    maxX = maxY = 1;
  }
  let res = resolutionM;
  const margin = 0.5;
  let width = Math.ceil((maxX - minX + 2 * margin) / res);
  let height = Math.ceil((maxY - minY + 2 * margin) / res);
  while (width * height > MAX_CELLS) {
    res *= 2;
    width = Math.ceil((maxX - minX + 2 * margin) / res);
    height = Math.ceil((maxY - minY + 2 * margin) / res);
  }
  const originX = minX - margin, originY = minY - margin;
  const data = new Int8Array(width * height).fill(-1);
  const cell = (x: number, y: number): number => {
    const ix = Math.floor((x - originX) / res), iy = Math.floor((y - originY) / res);
    return ix >= 0 && iy >= 0 && ix < width && iy < height ? iy * width + ix : -1;
  };
  for (const k of keyframes) {
    const c = Math.cos(k.pose.theta), s = Math.sin(k.pose.theta);
    for (let i = 0; i < k.ranges.length; i++) {
      const r = k.ranges[i]!;
      if (!(r > 0) || r > maxBeamM) continue;
      const a = k.angleMin + i * k.angleIncrement;
      const dx = c * Math.cos(a) - s * Math.sin(a), dy = s * Math.cos(a) + c * Math.sin(a);
      const stop = r - res;
      for (let t = 0; t < stop; t += res * 0.7) {
        const j = cell(k.pose.x + dx * t, k.pose.y + dy * t);
        if (j >= 0) data[j] = 0;
      }
    }
  }
  for (const sg of segments) {
    const len = Math.hypot(sg.x2 - sg.x1, sg.y2 - sg.y1);
    const n = Math.max(1, Math.ceil(len / (res * 0.5)));
    for (let i = 0; i <= n; i++) {
      const j = cell(sg.x1 + ((sg.x2 - sg.x1) * i) / n, sg.y1 + ((sg.y2 - sg.y1) * i) / n);
      if (j >= 0) data[j] = 100;
    }
  }
  return { resolution: res, originX, originY, width, height, data };
}
