/**
 * GridSlam's optimise stage: the SE(2) pose graph is solved (Levenberg–Marquardt, Huber on
 * loop edges), then loop edges that still disagree with the rest are dropped as wrong and the
 * graph solved again. Optimising costs tens of milliseconds on large graphs, so closures are
 * batched: `OptimizeSchedule` says when.
 */
import type { GridSlamParams } from './params.js';
import type { PoseGraph } from './pose-graph.js';

/** Levenberg–Marquardt iterations per solve: the graph starts near its optimum (the last one plus a few edges). */
const OPTIMIZE_ITERATIONS = 10;

/** Solves the graph and drops contradicting loop edges (re-solving if any); returns how many were dropped. */
export function optimizeAndPrune(graph: PoseGraph, P: Pick<GridSlamParams, 'closureMaxResidual' | 'closureMaxResidualAngle'>): number {
  graph.optimize(OPTIMIZE_ITERATIONS);
  let dropped = 0;
  const err = new Float64Array(3);
  for (const e of graph.edges) {
    if (e.kind !== 'loop' || !e.enabled) continue;
    graph.edgeError(e, err);
    if (Math.hypot(err[0]!, err[1]!) > P.closureMaxResidual || Math.abs(err[2]!) > P.closureMaxResidualAngle) {
      e.enabled = false;
      dropped++;
    }
  }
  if (dropped > 0) graph.optimize(OPTIMIZE_ITERATIONS);
  return dropped;
}

/** Optimise when closures are pending and optimizeEveryNodes nodes, or optimizeEveryMetres of travel, went by. */
export class OptimizeSchedule {
  private nodesSince = 0;
  private pathAt = 0;

  constructor(private readonly P: Pick<GridSlamParams, 'optimizeEveryNodes' | 'optimizeEveryMetres'>) {}

  nodeAdded(): void {
    this.nodesSince++;
  }

  due(pendingClosures: number, pathLength: number): boolean {
    return pendingClosures > 0 && (this.nodesSince >= this.P.optimizeEveryNodes || pathLength - this.pathAt >= this.P.optimizeEveryMetres);
  }

  /** An optimisation ran after `pathLength` metres. */
  done(pathLength: number): void {
    this.nodesSince = 0;
    this.pathAt = pathLength;
  }
}
