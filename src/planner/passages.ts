/**
 * Possible passages and the ones already looked at. When no path fits the robot, the map may
 * still be wrong about a narrow place: walls drawn a few centimetres too thick close a doorway
 * that is really open. GridPlanner's "look" search lets a path cross such a place — a cell
 * narrower than the robot needs but not hopeless (CostMap.relaxed) — and drives to it, to see it
 * from close by with the latest scans. If it is still too narrow from there, it is settled: no
 * later search may cross it. "Unreachable" needs every such place settled (passages.md in
 * docs/planners.md).
 */
import type { Point2 } from '../core/pose.js';
import type { CostMap } from './inflation.js';
import { cellCentre } from './planning-grid.js';

/** Key of the global cell (at `res`) whose centre is nearest (x, y). */
function key(x: number, y: number, res: number): number {
  const kx = Math.round(x / res) + (1 << 20);
  const ky = Math.round(y / res) + (1 << 20);
  return kx * (1 << 21) + ky;
}

/** Narrow places looked at from close by and found too narrow, as map-frame cells. */
export class SettledPassages {
  private readonly cells = new Set<number>();
  /** Where each settled passage was (for the reason given when the goal is unreachable). */
  readonly places: Point2[] = [];

  get size(): number {
    return this.places.length;
  }

  /** Does cell i of the cost map's grid lie in a settled passage? */
  has(cm: CostMap, i: number): boolean {
    const c = cellCentre(cm.grid, i);
    return this.cells.has(key(c.x, c.y, cm.grid.resolution));
  }

  /** A predicate over cells of grids laid out like `grid` (for InflationOptions.relaxed). */
  predicate(grid: CostMap['grid']): (i: number) => boolean {
    if (this.cells.size === 0) return () => false;
    const { width, originX, originY, resolution: res } = grid;
    return (i) => {
      const cx = i % width;
      const cy = (i - cx) / width;
      return this.cells.has(key(originX + (cx + 0.5) * res, originY + (cy + 0.5) * res, res));
    };
  }

  /** Settles every relaxed cell of `cm` within `radius` of `at` [m]; returns how many. */
  settle(cm: CostMap, at: Point2, radius: number): number {
    const g = cm.grid;
    const res = g.resolution;
    const k = Math.ceil(radius / res);
    const cx0 = Math.floor((at.x - g.originX) / res);
    const cy0 = Math.floor((at.y - g.originY) / res);
    let n = 0;
    for (let cy = Math.max(0, cy0 - k); cy <= Math.min(g.height - 1, cy0 + k); cy++) {
      for (let cx = Math.max(0, cx0 - k); cx <= Math.min(g.width - 1, cx0 + k); cx++) {
        const i = cy * g.width + cx;
        if (!cm.relaxed[i]) continue;
        const c = cellCentre(g, i);
        if (Math.hypot(c.x - at.x, c.y - at.y) > radius) continue;
        this.cells.add(key(c.x, c.y, res));
        n++;
      }
    }
    this.places.push({ x: at.x, y: at.y });
    return n;
  }
}

export interface Pinch {
  /** The first cell of the path that only the relaxed search may cross [m]. */
  at: Point2;
  /** Index into the path's cells of that cell. */
  cell: number;
}

/** The first relaxed cell along a look path's cells, or null if it crosses none. */
export function firstPinch(cm: CostMap, cells: readonly number[]): Pinch | null {
  for (let k = 0; k < cells.length; k++) {
    if (cm.relaxed[cells[k]!]) return { at: cellCentre(cm.grid, cells[k]!), cell: k };
  }
  return null;
}

/**
 * The cells of the path up to `backoff` metres (measured along the cells) short of cells[upTo]:
 * where the robot goes to look at the passage. At least the first cell.
 */
export function approachCells(cm: CostMap, cells: readonly number[], upTo: number, backoff: number): number[] {
  let left = backoff;
  let k = upTo;
  while (k > 0 && left > 0) {
    const a = cellCentre(cm.grid, cells[k - 1]!);
    const b = cellCentre(cm.grid, cells[k]!);
    left -= Math.hypot(b.x - a.x, b.y - a.y);
    k--;
  }
  return cells.slice(0, k + 1);
}
