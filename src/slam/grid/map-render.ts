/**
 * The global occupancy grid: every submap drawn at its optimised pose and their log-odds
 * summed (so loop closure re-renders the map for free: submaps move, their insides don't).
 * Output follows ROS nav_msgs/OccupancyGrid: 0..100 percent, −1 unknown.
 */
import type { Pose2 } from '../../core/pose.js';
import type { OccupancyGrid } from '../../core/types.js';
import { BYTE_TO_LOG_ODDS, type FrozenGrid } from './submap.js';

export interface PlacedSubmap {
  grid: FrozenGrid;
  /** Transform from the submap's (local) frame to the map frame. */
  toMap: Pose2;
}

export function renderSubmaps(placed: PlacedSubmap[], resolution: number): OccupancyGrid {
  let x0 = Infinity;
  let y0 = Infinity;
  let x1 = -Infinity;
  let y1 = -Infinity;
  for (const { grid: g, toMap: T } of placed) {
    if (g.width === 0) continue;
    const c = Math.cos(T.theta);
    const s = Math.sin(T.theta);
    for (const [lx, ly] of [
      [g.originX, g.originY],
      [g.originX + g.width * g.resolution, g.originY],
      [g.originX, g.originY + g.height * g.resolution],
      [g.originX + g.width * g.resolution, g.originY + g.height * g.resolution],
    ] as const) {
      const wx = T.x + c * lx - s * ly;
      const wy = T.y + s * lx + c * ly;
      x0 = Math.min(x0, wx);
      y0 = Math.min(y0, wy);
      x1 = Math.max(x1, wx);
      y1 = Math.max(y1, wy);
    }
  }
  if (!(x1 > x0)) return { resolution, originX: 0, originY: 0, width: 0, height: 0, data: new Int8Array(0) };
  const originX = Math.floor(x0 / resolution) * resolution;
  const originY = Math.floor(y0 / resolution) * resolution;
  const width = Math.ceil((x1 - originX) / resolution) + 1;
  const height = Math.ceil((y1 - originY) / resolution) + 1;
  const sum = new Float32Array(width * height);
  const seen = new Uint8Array(width * height);
  for (const { grid: g, toMap: T } of placed) {
    if (g.width === 0) continue;
    const c = Math.cos(T.theta);
    const s = Math.sin(T.theta);
    // Bounding box of the placed submap in map cells.
    let bx0 = Infinity, by0 = Infinity, bx1 = -Infinity, by1 = -Infinity;
    for (const [lx, ly] of [
      [g.originX, g.originY],
      [g.originX + g.width * g.resolution, g.originY],
      [g.originX, g.originY + g.height * g.resolution],
      [g.originX + g.width * g.resolution, g.originY + g.height * g.resolution],
    ] as const) {
      const wx = T.x + c * lx - s * ly;
      const wy = T.y + s * lx + c * ly;
      bx0 = Math.min(bx0, wx); by0 = Math.min(by0, wy); bx1 = Math.max(bx1, wx); by1 = Math.max(by1, wy);
    }
    const cx0 = Math.max(0, Math.floor((bx0 - originX) / resolution));
    const cy0 = Math.max(0, Math.floor((by0 - originY) / resolution));
    const cx1 = Math.min(width - 1, Math.floor((bx1 - originX) / resolution));
    const cy1 = Math.min(height - 1, Math.floor((by1 - originY) / resolution));
    const inv = 1 / g.resolution;
    // Inverse mapping: for each map cell centre, the submap cell it falls in (nearest neighbour).
    for (let cy = cy0; cy <= cy1; cy++) {
      const wy = originY + (cy + 0.5) * resolution - T.y;
      for (let cx = cx0; cx <= cx1; cx++) {
        const wx = originX + (cx + 0.5) * resolution - T.x;
        const lx = c * wx + s * wy;
        const ly = -s * wx + c * wy;
        const ix = Math.floor((lx - g.originX) * inv);
        const iy = Math.floor((ly - g.originY) * inv);
        if (ix < 0 || iy < 0 || ix >= g.width || iy >= g.height) continue;
        const v = g.data[iy * g.width + ix]!;
        if (v === 0) continue;
        const k = cy * width + cx;
        sum[k]! += BYTE_TO_LOG_ODDS[v]!;
        seen[k] = 1;
      }
    }
  }
  const data = new Int8Array(width * height);
  for (let k = 0; k < data.length; k++) {
    data[k] = seen[k] ? Math.round(100 / (1 + Math.exp(-sum[k]!))) : -1;
  }
  return { resolution, originX, originY, width, height, data };
}
