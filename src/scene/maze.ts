/**
 * A perfect maze (exactly one path between any two cells) on a grid of square cells, by
 * randomised depth-first search (recursive backtracker) with a seeded Rng. Walls come out
 * merged: collinear neighbouring wall pieces become one segment.
 */
import { Rng } from '../core/rng.js';
import type { Wall } from './types.js';

export interface MazeOptions {
  cols: number;
  rows: number;
  /** Cell edge [m]; the corridor width (walls have no thickness). */
  cell: number;
  seed: number;
  /** Lower-left corner [m]. */
  originX?: number;
  originY?: number;
}

/** Walls [x1, y1, x2, y2] of the maze, outer boundary included. */
export function mazeWalls(o: MazeOptions): Wall[] {
  const { cols, rows, cell } = o;
  const ox = o.originX ?? 0;
  const oy = o.originY ?? 0;
  const rng = new Rng(o.seed);
  // h[j][i]: wall on the horizontal line y = j below cell row j, for column i (j = 0..rows).
  const h = Array.from({ length: rows + 1 }, () => new Array<boolean>(cols).fill(true));
  // v[j][i]: wall on the vertical line x = i left of cell column i, in row j (i = 0..cols).
  const v = Array.from({ length: rows }, () => new Array<boolean>(cols + 1).fill(true));
  const seen = Array.from({ length: rows }, () => new Array<boolean>(cols).fill(false));
  const stack: [number, number][] = [[0, 0]];
  seen[0]![0] = true;
  while (stack.length > 0) {
    const [i, j] = stack[stack.length - 1]!;
    const options: [number, number][] = [];
    if (i > 0 && !seen[j]![i - 1]) options.push([i - 1, j]);
    if (i < cols - 1 && !seen[j]![i + 1]) options.push([i + 1, j]);
    if (j > 0 && !seen[j - 1]![i]) options.push([i, j - 1]);
    if (j < rows - 1 && !seen[j + 1]![i]) options.push([i, j + 1]);
    if (options.length === 0) {
      stack.pop();
      continue;
    }
    const [ni, nj] = options[rng.int(0, options.length - 1)]!;
    if (ni !== i) v[j]![Math.max(i, ni)] = false;
    else h[Math.max(j, nj)]![i] = false;
    seen[nj]![ni] = true;
    stack.push([ni, nj]);
  }
  const out: Wall[] = [];
  for (let j = 0; j <= rows; j++) {
    let runStart = -1;
    for (let i = 0; i <= cols; i++) {
      const on = i < cols && h[j]![i]!;
      if (on && runStart < 0) runStart = i;
      if (!on && runStart >= 0) {
        out.push([ox + runStart * cell, oy + j * cell, ox + i * cell, oy + j * cell]);
        runStart = -1;
      }
    }
  }
  for (let i = 0; i <= cols; i++) {
    let runStart = -1;
    for (let j = 0; j <= rows; j++) {
      const on = j < rows && v[j]![i]!;
      if (on && runStart < 0) runStart = j;
      if (!on && runStart >= 0) {
        out.push([ox + i * cell, oy + runStart * cell, ox + i * cell, oy + j * cell]);
        runStart = -1;
      }
    }
  }
  return out;
}
