/**
 * A* on an 8-connected cost grid (Hart, Nilsson & Raphael 1968) with the octile distance
 * as heuristic. Admissible because every cell costs at least 1 per metre, so the path is
 * optimal on the grid. Diagonal moves may not cut a blocked corner unless the caller says the
 * costs are of an inflated configuration space in which that is safe (`cutCorners`). Typed arrays, the
 * project's binary heap with lazy deletion; no allocation per expansion.
 */
import { MinHeap } from '../core/heap.js';

export interface AStarResult {
  /** Cell indices from start to goal, or null when no path exists. */
  path: number[] | null;
  /** Path cost [m·cost factor]. */
  cost: number;
  /** Cells expanded (a measure of the work done). */
  expanded: number;
}

const SQRT2 = Math.SQRT2;
/** Heap storage reserved up front [pairs]: one per cell, capped at 4 MB of keys (it doubles if a search needs more). */
const HEAP_START_CAPACITY = 1 << 19;

/**
 * cost[i]: traversal factor of cell i (≥ 1, Infinity = blocked). Edge cost is the step
 * length [cells] times the mean factor of its two cells, scaled by `resolution` [m].
 * cutCorners: a diagonal step between two open cells is allowed whatever its corners are. Safe
 * when a cell is blocked by its centre's clearance being below a radius R of at least a cell:
 * clearance is 1-Lipschitz, so along the step it stays above √(R² − (cell·√2/2)²) (3.4 mm less
 * at R = 0.185 m, 5 cm cells), and no obstacle lies between. Without it, a channel at 45° that
 * leaves the robot centre a band of ±4 cm has no path unless the cells line up within 5 mm.
 */
export function aStar(
  cost: Float32Array,
  width: number,
  height: number,
  start: number,
  goal: number,
  resolution = 1,
  cutCorners = false,
): AStarResult {
  const n = width * height;
  if (start < 0 || goal < 0 || start >= n || goal >= n) return { path: null, cost: Infinity, expanded: 0 };
  if (!Number.isFinite(cost[start]!) || !Number.isFinite(cost[goal]!)) return { path: null, cost: Infinity, expanded: 0 };
  const g = new Float64Array(n).fill(Infinity);
  const parent = new Int32Array(n).fill(-1);
  const closed = new Uint8Array(n);
  const heap = new MinHeap(Math.min(n, HEAP_START_CAPACITY));
  const gx = goal % width;
  const gy = (goal - gx) / width;
  const h = (i: number): number => {
    const x = i % width;
    const dx = Math.abs(x - gx);
    const dy = Math.abs((i - x) / width - gy);
    return dx > dy ? dx - dy + SQRT2 * dy : dy - dx + SQRT2 * dx;
  };
  g[start] = 0;
  heap.push(start, h(start));
  let expanded = 0;
  while (heap.size > 0) {
    const cur = heap.pop();
    if (closed[cur]) continue;
    closed[cur] = 1;
    expanded++;
    if (cur === goal) break;
    const cx = cur % width;
    const cy = (cur - cx) / width;
    const gc = g[cur]!;
    const kc = cost[cur]!;
    for (let dy = -1; dy <= 1; dy++) {
      const ny = cy + dy;
      if (ny < 0 || ny >= height) continue;
      for (let dx = -1; dx <= 1; dx++) {
        if (dx === 0 && dy === 0) continue;
        const nx = cx + dx;
        if (nx < 0 || nx >= width) continue;
        const ni = ny * width + nx;
        if (closed[ni]) continue;
        const kn = cost[ni]!;
        if (kn === Infinity) continue;
        let step = 1;
        if (dx !== 0 && dy !== 0) {
          // No squeezing diagonally between two blocked cells.
          if (!cutCorners && (cost[cy * width + nx] === Infinity || cost[ny * width + cx] === Infinity)) continue;
          step = SQRT2;
        }
        const ng = gc + step * 0.5 * (kc + kn);
        if (ng < g[ni]!) {
          g[ni] = ng;
          parent[ni] = cur;
          heap.push(ni, ng + h(ni));
        }
      }
    }
  }
  if (!closed[goal]) return { path: null, cost: Infinity, expanded };
  const path: number[] = [];
  for (let i = goal; i !== -1; i = parent[i]!) path.push(i);
  path.reverse();
  return { path, cost: g[goal]! * resolution, expanded };
}
