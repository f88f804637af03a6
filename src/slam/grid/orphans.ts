/**
 * Scans between two carries that never matched (Intel `kidnap` seed 1, scans 846–851: carried,
 * six scans the wide search could not place, carried again before the new segment's first scan).
 * No odometry reaches them: the old segment's chain misses the first carry, the new segment's
 * first node the second. So they are kept as a group, their relative poses as the odometry
 * between the two carries has them (until then they stay where the new segment's first node
 * put them). At the end of the run (trajectory()) the group is looked for like a global
 * closure: one scan at a time, the middle one first, around the node whose view is most like
 * it, in any finished submap, at any heading, 90 % of its points on walls and no rival; then
 * the group's scan farthest from it must match where that place and the odometry put it. Only
 * then are the scans placed there. The map is not touched.
 */
import { between, compose, type Pose2 } from '../../core/pose.js';
import { angleDiff } from '../../core/angle.js';
import { verifyClosure, type ClosureCheckParams } from './loop-closure.js';
import type { SearchWindow } from './match-grid.js';
import { subsample } from './scan-points.js';
import type { Submap, SubmapMatcher } from './submap.js';
import type { SubmapManager } from './submaps.js';
import type { Trajectory } from './trajectory.js';
import type { LoopCloser } from './closures.js';

/** Scans (indices, in order) and their points (robot frame), between two carries. */
export interface OrphanGroup {
  scans: number[];
  points: Float64Array[];
}

/** Groups kept for the end of the run (the oldest are dropped). */
export const MAX_ORPHAN_GROUPS = 8;
/** The group's first find must put this share of its points on walls (as a global search's must). */
const FIND_MIN_HIT_SHARE = 0.9;
/** The second scan is searched this far around where the find and the odometry put it, and must land within half of it. */
const CONFIRM: SearchWindow = { linear: 0.6, angular: (8 * Math.PI) / 180 };

/** Scans tried as a find, over all groups: each is a global search (0.05–0.35 s). */
const MAX_TRIES = 24;

/** What a find needs: the view that leads it, the submaps' matchers, the checks. */
interface OrphanSearch {
  /** The finished submap and the pose (its frame) of the node whose view is most like `points`, or null. */
  alike(points: Float64Array): { submap: Submap; predicted: Pose2 } | null;
  matcher(s: Submap): SubmapMatcher;
  params: ClosureCheckParams & { closureWindowMax: number };
}

/** Places the groups that a find (among every finished submap) and a confirmation agree on; returns how many scans moved. */
export function placeOrphans(groups: readonly OrphanGroup[], traj: Trajectory, closer: LoopCloser, submaps: SubmapManager, params: OrphanSearch['params']): number {
  const finished = submaps.all.filter((s) => s.finished && s.frozen!.width > 0);
  const search: OrphanSearch = { alike: (pts) => closer.alikePlace(pts, finished, traj), matcher: (s) => submaps.matcher(s), params };
  let moved = 0;
  let tries = 0;
  for (const g of groups) {
    if (g.scans.length < 2) continue;
    const local = g.scans.map((i) => traj.scanLocal(i));
    // The middle scan first, then the others outwards: a corridor's scan may have a rival where another's has none.
    const order = g.scans.map((_, k) => k).sort((a, b) => Math.abs(a - (g.scans.length >> 1)) - Math.abs(b - (g.scans.length >> 1)));
    for (const k of order) {
      if (tries++ >= MAX_TRIES) return moved;
      const place = findOrphan(g, local, k, search);
      if (!place) continue;
      g.scans.forEach((i, j) => traj.placeScan(i, compose(place.pose, between(local[k]!, local[j]!)), place.submap.anchorNode));
      moved += g.scans.length;
      break;
    }
  }
  return moved;
}

/** Scan k of the group found like a global closure and confirmed by the group's scan farthest from it: its place, or null. */
function findOrphan(g: OrphanGroup, local: Pose2[], k: number, search: OrphanSearch): { submap: Submap; pose: Pose2 } | null {
  const P = search.params;
  const hit = search.alike(g.points[k]!);
  if (!hit) return null;
  const matcher = search.matcher(hit.submap);
  const strict = { ...P, closureMinHitShare: Math.max(P.closureMinHitShare, FIND_MIN_HIT_SHARE), closureRivalMustMatch: true };
  const found = verifyClosure(matcher, g.points[k]!, hit.predicted, { linear: P.closureWindowMax, angular: Math.PI }, strict);
  if (!found.accepted) return null;
  const other = g.scans.length - 1 - k > k ? g.scans.length - 1 : 0;
  const expected = compose(found.pose, between(local[k]!, local[other]!));
  const check = verifyClosure(matcher, g.points[other]!, expected, CONFIRM, P);
  if (!check.accepted) return null;
  const off = Math.hypot(check.pose.x - expected.x, check.pose.y - expected.y);
  if (off > CONFIRM.linear / 2 || Math.abs(angleDiff(check.pose.theta, expected.theta)) > CONFIRM.angular / 2) return null;
  return { submap: hit.submap, pose: found.pose };
}

/**
 * A new segment's first node `id` adopts the scans kept since the engine began to fail
 * (`failingSince`): the odometry from them to it is as the local frame has it. Unless this scan
 * was itself carried: then the scans since an earlier carry of the failing run (at `carriedAt`)
 * are returned as a group for the end of the run (points subsampled to `maxPoints`); they stay
 * adopted until a find places them (the old chain misses the earlier carry as this node misses
 * the later one). Else null.
 */
export function adoptFailing(traj: Trajectory, id: number, run: { failingSince: number; carriedAt: number; carried: boolean }, kept: { scan: number; points: Float64Array }[], maxPoints: number): OrphanGroup | null {
  if (run.failingSince < 0) return null;
  traj.rereference(run.failingSince, id);
  if (!run.carried || run.carriedAt < run.failingSince) return null;
  const group = kept.filter((k) => k.scan >= run.carriedAt);
  return group.length > 0 ? { scans: group.map((k) => k.scan), points: group.map((k) => subsample(k.points, maxPoints).slice()) } : null;
}
