/**
 * Can a disc of radius r drive from one point to another without touching a wall? A flood
 * fill over a grid of cell centres whose clearance (distance to the nearest wall) exceeds
 * r + resolution/2, so the straight moves between 4-neighbours are collision-free too.
 * Used to check presets and generated scenes; conservative by half a cell.
 */
import type { Point2 } from '../core/pose.js';
import type { World } from './world.js';

/** 5 cm: finer than any door margin we care about, coarse enough to fill a floor in ~0.1 s. */
export const DEFAULT_REACH_RESOLUTION = 0.05;

export interface ReachOptions {
  /** Grid cell [m]. */
  resolution?: number;
  /** Extra free space searched around the walls' bounding box [m]. */
  margin?: number;
}

export function isReachable(world: World, from: Point2, to: Point2, radius: number, opts: ReachOptions = {}): boolean {
  const res = opts.resolution ?? DEFAULT_REACH_RESOLUTION;
  const margin = opts.margin ?? 1;
  let minX = Math.min(from.x, to.x);
  let minY = Math.min(from.y, to.y);
  let maxX = Math.max(from.x, to.x);
  let maxY = Math.max(from.y, to.y);
  const w = world.walls;
  for (let i = 0; i < w.length; i += 2) {
    minX = Math.min(minX, w[i]!);
    maxX = Math.max(maxX, w[i]!);
    minY = Math.min(minY, w[i + 1]!);
    maxY = Math.max(maxY, w[i + 1]!);
  }
  minX -= margin;
  minY -= margin;
  const cols = Math.ceil((maxX + margin - minX) / res) + 1;
  const rows = Math.ceil((maxY + margin - minY) / res) + 1;
  const need = radius + res / 2;
  // 0 = unknown, 1 = free and queued, 2 = blocked.
  const state = new Uint8Array(cols * rows);
  const free = (c: number, r: number): boolean => {
    const k = r * cols + c;
    if (state[k] === 0) state[k] = world.nearestWallDistance(minX + c * res, minY + r * res) > need ? 3 : 2;
    return state[k] === 3;
  };
  const cellOf = (p: Point2): [number, number] => [Math.round((p.x - minX) / res), Math.round((p.y - minY) / res)];
  const [sc, sr] = cellOf(from);
  const [gc, gr] = cellOf(to);
  if (!free(sc, sr) || !free(gc, gr)) return false;
  const queue = new Int32Array(cols * rows);
  let head = 0;
  let tail = 0;
  queue[tail++] = sr * cols + sc;
  state[sr * cols + sc] = 1;
  while (head < tail) {
    const k = queue[head++]!;
    const c = k % cols;
    const r = (k - c) / cols;
    if (c === gc && r === gr) return true;
    const nb = [
      [c + 1, r],
      [c - 1, r],
      [c, r + 1],
      [c, r - 1],
    ] as const;
    for (const [nc, nr] of nb) {
      if (nc < 0 || nr < 0 || nc >= cols || nr >= rows) continue;
      if (!free(nc, nr)) continue;
      state[nr * cols + nc] = 1;
      queue[tail++] = nr * cols + nc;
    }
  }
  return false;
}
