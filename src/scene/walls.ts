/** Builders of wall lists for scenes written in code (presets, generated scenarios). */
import type { Scene, Wall } from './types.js';

/** A horizontal wall at y from x0 to x1 with door gaps [a, b] (sorted, inside [x0, x1]). */
export function hWall(y: number, x0: number, x1: number, doors: [number, number][] = []): Wall[] {
  const out: Wall[] = [];
  let x = x0;
  for (const [a, b] of doors) {
    if (a > x) out.push([x, y, a, y]);
    x = b;
  }
  if (x1 > x) out.push([x, y, x1, y]);
  return out;
}

/** A vertical wall at x from y0 to y1 with door gaps [a, b]. */
export function vWall(x: number, y0: number, y1: number, doors: [number, number][] = []): Wall[] {
  return hWall(x, y0, y1, doors).map(([a, , b]) => [x, a, x, b] as Wall);
}

/** The four sides of an axis-aligned box (a room, a table, a column, a cabinet). */
export function box(x0: number, y0: number, x1: number, y1: number): Wall[] {
  return [
    [x0, y0, x1, y0],
    [x1, y0, x1, y1],
    [x1, y1, x0, y1],
    [x0, y1, x0, y0],
  ];
}

/** The bounding box of a scene's walls [m]. */
export function sceneBounds(scene: Pick<Scene, 'walls'>): { minX: number; minY: number; maxX: number; maxY: number } {
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (const [x1, y1, x2, y2] of scene.walls) {
    minX = Math.min(minX, x1, x2);
    maxX = Math.max(maxX, x1, x2);
    minY = Math.min(minY, y1, y2);
    maxY = Math.max(maxY, y1, y2);
  }
  return { minX, minY, maxX, maxY };
}

/**
 * The wall from a to b with a gap in it: `w` metres of opening starting `u` metres from a
 * (measured along the wall). Returns the pieces either side (none where the gap reaches an end).
 */
export function wallWithGap(a: { x: number; y: number }, b: { x: number; y: number }, u: number, w: number): Wall[] {
  const L = Math.hypot(b.x - a.x, b.y - a.y);
  const ux = (b.x - a.x) / L;
  const uy = (b.y - a.y) / L;
  const out: Wall[] = [];
  if (u > 1e-9) out.push([a.x, a.y, a.x + ux * u, a.y + uy * u]);
  if (u + w < L - 1e-9) out.push([a.x + ux * (u + w), a.y + uy * (u + w), b.x, b.y]);
  return out;
}

/** A square post (a chair leg, a baluster) of side `size` centred at (x, y). */
export function post(x: number, y: number, size: number): Wall[] {
  const h = size / 2;
  return box(x - h, y - h, x + h, y + h);
}
