/**
 * Obstacle inflation: the clearance of every planning cell (distance to the nearest
 * occupied cell, from the exact distance transform) and the traversal cost derived from
 * it. A cell whose clearance is below the robot radius plus a margin is blocked; a band
 * beyond it costs more, so paths keep off walls when there is room; unknown cells are
 * passable at a premium so the robot explores but prefers what it has seen.
 */
import { distanceTransform } from '../core/distance-transform.js';
import { OCCUPIED, UNKNOWN, type PlanningGrid } from './planning-grid.js';

export interface InflationOptions {
  /** Clearance below which a cell is blocked [m]: robot body radius + safety margin. */
  blockedRadius: number;
  /** Clearance up to which the proximity cost applies [m]. */
  costRadius: number;
  /** Extra cost factor at the blocked edge, falling quadratically to 0 at costRadius. */
  proximityWeight: number;
  /** Extra cost factor of an unknown cell (0 = as cheap as free space). */
  unknownPenalty: number;
}

export interface CostMap {
  grid: PlanningGrid;
  /** Clearance [m] of each cell centre to the nearest occupied cell's nearest edge. */
  clearance: Float32Array;
  /** Traversal cost factor per cell (≥ 1), or Infinity when blocked. */
  cost: Float32Array;
  options: InflationOptions;
}

export function inflate(grid: PlanningGrid, options: InflationOptions): CostMap {
  const n = grid.width * grid.height;
  const seeds = new Uint8Array(n);
  for (let i = 0; i < n; i++) seeds[i] = grid.state[i] === OCCUPIED ? 1 : 0;
  const dist = distanceTransform(seeds, grid.width, grid.height);
  const clearance = new Float32Array(n);
  const cost = new Float32Array(n);
  const res = grid.resolution;
  const band = Math.max(1e-9, options.costRadius - options.blockedRadius);
  for (let i = 0; i < n; i++) {
    // Centre-to-centre distance minus half a cell: the obstacle may fill its cell up to the edge.
    const c = Math.max(0, dist[i]! * res - res / 2);
    clearance[i] = grid.state[i] === OCCUPIED ? 0 : c;
    if (grid.state[i] === OCCUPIED || c < options.blockedRadius) {
      cost[i] = Infinity;
      continue;
    }
    let k = 1;
    if (c < options.costRadius) {
      const t = (options.costRadius - c) / band;
      k += options.proximityWeight * t * t;
    }
    if (grid.state[i] === UNKNOWN) k += options.unknownPenalty;
    cost[i] = k;
  }
  return { grid, clearance, cost, options };
}
