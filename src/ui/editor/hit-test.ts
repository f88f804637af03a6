import type { Point2 } from '../../core/pose.js';
import { pointSegmentDistance } from '../../core/segment.js';

type Wall = readonly [number, number, number, number];

/** Index of the wall nearest to p within `radiusM`, or -1. */
export function pickWall(walls: readonly Wall[], p: Point2, radiusM: number): number {
  let best = -1;
  let bestD = radiusM;
  for (let i = 0; i < walls.length; i++) {
    const w = walls[i]!;
    const d = pointSegmentDistance({ x1: w[0], y1: w[1], x2: w[2], y2: w[3] }, p);
    if (d <= bestD) {
      bestD = d;
      best = i;
    }
  }
  return best;
}

/** Indices of the walls with both ends inside the box (rubber-band selection). */
export function wallsInBox(walls: readonly Wall[], a: Point2, b: Point2): number[] {
  const minX = Math.min(a.x, b.x);
  const maxX = Math.max(a.x, b.x);
  const minY = Math.min(a.y, b.y);
  const maxY = Math.max(a.y, b.y);
  const inside = (x: number, y: number): boolean => x >= minX && x <= maxX && y >= minY && y <= maxY;
  const out: number[] = [];
  walls.forEach((w, i) => {
    if (inside(w[0], w[1]) && inside(w[2], w[3])) out.push(i);
  });
  return out;
}
