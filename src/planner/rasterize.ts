/**
 * Wall segments to an occupancy grid: every cell a wall passes through is occupied, all
 * others free (a fully known map). Tests use it as a perfect SLAM map and as "the true
 * map" to plan the shortest path on (src/pilot/shortest.ts rasterises its own window).
 */
import type { Pose2 } from '../core/pose.js';
import type { OccupancyGrid } from '../core/types.js';

/** walls as [x1, y1, x2, y2] [m], transformed by `frame` (e.g. map-from-world) first. */
export function rasterizeWalls(
  walls: readonly (readonly [number, number, number, number])[],
  resolution: number,
  frame: Pose2 = { x: 0, y: 0, theta: 0 },
  padding = 0.5,
): OccupancyGrid {
  const c = Math.cos(frame.theta);
  const s = Math.sin(frame.theta);
  const tw = walls.map(([x1, y1, x2, y2]) => [
    frame.x + c * x1 - s * y1,
    frame.y + s * x1 + c * y1,
    frame.x + c * x2 - s * y2,
    frame.y + s * x2 + c * y2,
  ]);
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (const [x1, y1, x2, y2] of tw) {
    minX = Math.min(minX, x1!, x2!);
    minY = Math.min(minY, y1!, y2!);
    maxX = Math.max(maxX, x1!, x2!);
    maxY = Math.max(maxY, y1!, y2!);
  }
  if (!Number.isFinite(minX)) {
    minX = minY = -1;
    maxX = maxY = 1;
  }
  const originX = Math.floor((minX - padding) / resolution) * resolution;
  const originY = Math.floor((minY - padding) / resolution) * resolution;
  // Up to and including the cell of the farthest point: with no padding a wall on the edge
  // (or a horizontal one) would otherwise fall outside (ceil of an exact multiple: 0 rows).
  const width = Math.floor((maxX + padding - originX) / resolution) + 1;
  const height = Math.floor((maxY + padding - originY) / resolution) + 1;
  const data = new Int8Array(width * height);
  for (const [x1, y1, x2, y2] of tw) {
    const len = Math.hypot(x2! - x1!, y2! - y1!);
    const steps = Math.max(1, Math.ceil(len / (resolution * 0.25)));
    for (let k = 0; k <= steps; k++) {
      const t = k / steps;
      const cx = Math.floor((x1! + (x2! - x1!) * t - originX) / resolution);
      const cy = Math.floor((y1! + (y2! - y1!) * t - originY) / resolution);
      if (cx >= 0 && cy >= 0 && cx < width && cy < height) data[cy * width + cx] = 100;
    }
  }
  return { resolution, originX, originY, width, height, data };
}
