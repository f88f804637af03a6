/**
 * GridPlanner's searches, from the most comfortable to the most hopeful, on one prepared grid
 * (the SLAM map with the latest scans applied, its clearance measured once):
 *  1. comfortable: clear of everything by body radius + margin;
 *  2. tight: body radius + the tight margin, for a passage narrower than comfortable that the
 *     robot still fits through (it is then driven slowly);
 *  3. look: tight, but a narrow place that has not been looked at closely may be crossed at a
 *     high cost (src/planner/passages.ts): the path leads to it so the robot can see it.
 */
import type { PlannerInput } from '../core/contracts.js';
import type { Point2 } from '../core/pose.js';
import { approachCells, firstPinch, type Pinch, type SettledPassages } from './passages.js';
import { searchPath, type PlanQuery, type PlanResult, type PreparedGrid } from './plan-path.js';
import { shortcutPath } from './shortcut.js';

export type Tier = 'comfortable' | 'tight' | 'look';

export interface TierQueries {
  comfortable: PlanQuery;
  tight: PlanQuery;
  /** Clearance a narrow place must have to be worth looking at [m], and the cost of crossing one cell of it. */
  look: { radius: number; penalty: number };
}

export type TierResult =
  | { ok: true; tier: Tier; result: Extract<PlanResult, { ok: true }>; pinch?: Pinch; path: Point2[] }
  | { ok: false; result: Extract<PlanResult, { ok: false }>; tight: PlanResult };

/**
 * A narrow passage is worth a detour this long: the tight path wins when the comfortable one is
 * longer than ratio × its length + slack [m]. Generous, since the tight path is driven at a
 * creep with centimetres a side: a wide opening half a metre further on is the better way; a
 * round trip of metres (often through unknown space that may well be closed) is not.
 */
const NARROW_WORTH_RATIO = 1.5;
const NARROW_WORTH_SLACK = 1.0;

/**
 * The comfortable search, else the tight one, else (when neither finds a way) the look search.
 * A comfortable path much longer than the straight line is checked against the tight one: a
 * round trip through unknown space must not win over a known narrow door beside the robot.
 */
export function searchTiers(prep: PreparedGrid, start: Point2, goal: Point2, q: TierQueries, settled: SettledPassages, approachBackoff: number): TierResult {
  const r = searchPath(prep, start, goal, q.comfortable);
  const straight = Math.hypot(goal.x - start.x, goal.y - start.y);
  if (r.ok && r.lengthM <= straight * NARROW_WORTH_RATIO + NARROW_WORTH_SLACK) return { ok: true, tier: 'comfortable', result: r, path: r.path };
  const t = searchPath(prep, start, goal, q.tight);
  if (r.ok && (!t.ok || r.lengthM <= t.lengthM * NARROW_WORTH_RATIO + NARROW_WORTH_SLACK)) return { ok: true, tier: 'comfortable', result: r, path: r.path };
  if (t.ok) return { ok: true, tier: 'tight', result: t, path: t.path };
  if (r.ok) return { ok: true, tier: 'comfortable', result: r, path: r.path };
  if (r.code !== 'no-path' && t.code !== 'no-path') return { ok: false, result: r, tight: t };
  const look = lookSearch(prep, start, goal, q, settled);
  if (!look.ok) return { ok: false, result: r, tight: t };
  const pinch = firstPinch(look.costMap, look.cells);
  if (!pinch) return { ok: true, tier: 'tight', result: look, path: look.path };
  const cells = approachCells(look.costMap, look.cells, pinch.cell, approachBackoff);
  const path = shortcutPath(look.costMap, cells, q.tight.preferredClearance);
  path[0] = { x: start.x, y: start.y };
  return { ok: true, tier: 'look', result: look, pinch, path };
}

/** The tight search with unsettled narrow places passable at a premium. */
export function lookSearch(prep: PreparedGrid, start: Point2, goal: Point2, q: TierQueries, settled: SettledPassages): PlanResult {
  const inflation = { ...q.tight.inflation, relaxed: { radius: q.look.radius, penalty: q.look.penalty, settled: settled.predicate(prep.grid) } };
  return searchPath(prep, start, goal, { ...q.tight, inflation });
}

/** The path from segment `segment` on, starting `skip` metres along it from the robot's position. */
export function pathAhead(pose: Point2, path: readonly Point2[], segment: number, skip: number): Point2[] {
  const pts: Point2[] = [{ x: pose.x, y: pose.y }, ...path.slice(segment + 1)];
  let left = skip;
  while (pts.length > 1 && left > 0) {
    const a = pts[0]!;
    const b = pts[1]!;
    const l = Math.hypot(b.x - a.x, b.y - a.y);
    if (l > left) {
      pts[0] = { x: a.x + ((b.x - a.x) * left) / l, y: a.y + ((b.y - a.y) * left) / l };
      break;
    }
    left -= l;
    pts.shift();
  }
  return pts;
}

/** The searches to any open cell within goalApproachRadius of the goal (the goal itself looks blocked). */
export function searchTiersNearGoal(prep: PreparedGrid, input: PlannerInput, q: TierQueries, settled: SettledPassages, radius: number, backoff: number): TierResult {
  const r = radius;
  const near = { ...q, comfortable: { ...q.comfortable, goalSlack: r }, tight: { ...q.tight, goalSlack: r } };
  return searchTiers(prep, input.pose, input.goal, near, settled, backoff);
}
