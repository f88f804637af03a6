/**
 * The geometry of the shortest-path reference's search window (src/pilot/shortest.ts): boxes,
 * the box round the ellipse no shorter path can leave, the walls clipped to and rasterised in a
 * window, and whether a point's free region stays inside its window.
 */
import type { Point2 } from '../core/pose.js';
import type { OccupancyGrid } from '../core/types.js';
import type { Wall } from '../scene/types.js';
import type { CostMap } from '../planner/inflation.js';

export interface Box {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

export const contains = (a: Box, b: Box): boolean => a.minX <= b.minX && a.minY <= b.minY && a.maxX >= b.maxX && a.maxY >= b.maxY;
export const clip = (a: Box, b: Box): Box => ({ minX: Math.max(a.minX, b.minX), minY: Math.max(a.minY, b.minY), maxX: Math.min(a.maxX, b.maxX), maxY: Math.min(a.maxY, b.maxY) });
export const grow = (b: Box, m: number): Box => ({ minX: b.minX - m, minY: b.minY - m, maxX: b.maxX + m, maxY: b.maxY + m });

export function boxOf(points: readonly Point2[], walls: readonly Wall[]): Box {
  const b = { minX: Infinity, minY: Infinity, maxX: -Infinity, maxY: -Infinity };
  const add = (x: number, y: number): void => {
    b.minX = Math.min(b.minX, x);
    b.minY = Math.min(b.minY, y);
    b.maxX = Math.max(b.maxX, x);
    b.maxY = Math.max(b.maxY, y);
  };
  for (const p of points) add(p.x, p.y);
  for (const w of walls) {
    add(w[0], w[1]);
    add(w[2], w[3]);
  }
  return b;
}

/** The box around the ellipse of points whose distances to a and b sum to at most `sum`. */
export function ellipseBox(a: Point2, b: Point2, sum: number): Box {
  const cx = (a.x + b.x) / 2;
  const cy = (a.y + b.y) / 2;
  const half = Math.max(sum, Math.hypot(b.x - a.x, b.y - a.y)) / 2;
  const focal = Math.hypot(b.x - a.x, b.y - a.y) / 2;
  const minor = Math.sqrt(Math.max(0, half * half - focal * focal));
  const phi = Math.atan2(b.y - a.y, b.x - a.x);
  const c = Math.cos(phi);
  const s = Math.sin(phi);
  const hx = Math.hypot(half * c, minor * s);
  const hy = Math.hypot(half * s, minor * c);
  return { minX: cx - hx, minY: cy - hy, maxX: cx + hx, maxY: cy + hy };
}

/** Liang–Barsky: the part of the segment inside the box, or null. */
export function clipSegment(w: Wall, b: Box): [number, number, number, number] | null {
  const [x1, y1, x2, y2] = w;
  const dx = x2 - x1;
  const dy = y2 - y1;
  let t0 = 0;
  let t1 = 1;
  for (const [p, q] of [
    [-dx, x1 - b.minX],
    [dx, b.maxX - x1],
    [-dy, y1 - b.minY],
    [dy, b.maxY - y1],
  ] as const) {
    if (p === 0) {
      if (q < 0) return null;
    } else {
      const t = q / p;
      if (p < 0) t0 = Math.max(t0, t);
      else t1 = Math.min(t1, t);
      if (t0 > t1) return null;
    }
  }
  return [x1 + t0 * dx, y1 + t0 * dy, x1 + t1 * dx, y1 + t1 * dy];
}

/** The walls inside `box` as an occupancy grid of `res` cells (all other cells free), aligned to multiples of res. */
export function rasterizeBox(walls: readonly Wall[], box: Box, res: number): OccupancyGrid {
  // floor(v / res) · res can round to just above v (14.35 at 5 cm: 14.350000000000001), and a
  // wall on the box's edge would fall off the grid.
  const below = (v: number): number => {
    const o = Math.floor(v / res) * res;
    return o > v ? o - res : o;
  };
  const originX = below(box.minX);
  const originY = below(box.minY);
  const width = Math.max(1, Math.ceil((box.maxX - originX) / res));
  const height = Math.max(1, Math.ceil((box.maxY - originY) / res));
  const data = new Int8Array(width * height);
  for (const w of walls) {
    const c = clipSegment(w, box);
    if (!c) continue;
    const [x1, y1, x2, y2] = c;
    const steps = Math.max(1, Math.ceil(Math.hypot(x2 - x1, y2 - y1) / (res * 0.25)));
    for (let k = 0; k <= steps; k++) {
      const t = k / steps;
      const cx = Math.floor((x1 + (x2 - x1) * t - originX) / res);
      const cy = Math.floor((y1 + (y2 - y1) * t - originY) / res);
      if (cx >= 0 && cy >= 0 && cx < width && cy < height) data[cy * width + cx] = 100;
    }
  }
  return { resolution: res, originX, originY, width, height, data };
}

/**
 * Whether the open cells reachable from p (8-connected, as A* moves) stay off the grid's
 * border: then nothing outside the window can connect p to anything.
 */
export function enclosed(cm: CostMap, p: Point2): boolean {
  const { width: W, height: H, resolution: res, originX, originY } = cm.grid;
  const cx = Math.floor((p.x - originX) / res);
  const cy = Math.floor((p.y - originY) / res);
  if (cx < 0 || cy < 0 || cx >= W || cy >= H) return false;
  const open = (i: number): boolean => Number.isFinite(cm.cost[i]!);
  const start = cy * W + cx;
  // A start or goal on a blocked cell is planPath's own answer (start-/goal-blocked), not this one.
  if (!open(start)) return false;
  const seen = new Uint8Array(W * H);
  const stack = [start];
  seen[start] = 1;
  while (stack.length > 0) {
    const i = stack.pop()!;
    const x = i % W;
    const y = (i - x) / W;
    if (x === 0 || y === 0 || x === W - 1 || y === H - 1) return false;
    for (let dy = -1; dy <= 1; dy++)
      for (let dx = -1; dx <= 1; dx++) {
        const j = i + dy * W + dx;
        if (!seen[j] && open(j)) {
          seen[j] = 1;
          stack.push(j);
        }
      }
  }
  return true;
}
