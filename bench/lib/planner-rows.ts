/** The rows of `rumbo bench planners` and what both its tables share. */
import type { Scene } from '../../src/scene/types.js';

export interface BenchScene {
  name: string;
  scene: Scene;
  reachable: boolean;
  /** Which table it belongs in. */
  set?: 'old' | 'narrow';
  /** A scene per seed (the narrow set's layouts): overrides `scene`. */
  sceneFor?: (seed: number) => { scene: Scene; passageM: number };
}

export interface RunRow {
  scene: string;
  set?: 'old' | 'narrow';
  /** Width of the passages the goal lies behind [m] (narrow set). */
  passageM?: number;
  motionDistortion?: boolean;
  planner: string;
  slam: string;
  seed: number;
  reachable: boolean;
  outcome: string;
  reason: string;
  collisions: number;
  pathLengthM: number;
  shortestPathM: number | null;
  simSeconds: number;
  wallSeconds: number;
  ateRmseM: number;
  finalGoalDistanceM: number;
}

export function success(r: RunRow): boolean {
  return r.reachable ? r.outcome === 'reached' : r.outcome === 'unreachable' && r.simSeconds <= 600;
}

export const mean = (xs: number[]): number => (xs.length ? xs.reduce((a, b) => a + b, 0) / xs.length : NaN);
export const f = (x: number, d = 2): string => (Number.isFinite(x) ? x.toFixed(d) : '–');

/** Rows grouped by (scene, planner, slam), in the order they first appear. */
export function groupRows(rows: readonly RunRow[]): Map<string, RunRow[]> {
  const groups = new Map<string, RunRow[]>();
  for (const r of rows) {
    const k = `${r.scene}|${r.planner}|${r.slam}`;
    if (!groups.has(k)) groups.set(k, []);
    groups.get(k)!.push(r);
  }
  return groups;
}

/** "outcome ×n" for each way the rows failed. */
export function failures(rs: readonly RunRow[]): string {
  const fails = new Map<string, number>();
  for (const r of rs) if (!success(r)) fails.set(r.outcome, (fails.get(r.outcome) ?? 0) + 1);
  return [...fails].map(([o, n]) => `${o} ×${n}`).join(', ');
}
