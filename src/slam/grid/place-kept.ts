/**
 * Scans kept off the map (a rejected match, a wide search's place waiting for the next scan to
 * confirm it) are reported where the chain of predictions put them: bridged between two matches
 * (trajectory.ts, bridgeKept), or moved with a relocalisation's jump. That is dead reckoning over
 * odometry the engine had just found wrong. Once a scan matches clearly again, the map around it
 * is the best witness of where they were: each is matched once more, from where the trajectory
 * has it, and moved there when the map places it clearly. The map is not touched (a kept scan
 * stays out of it); only the trajectory the user gets is. Intel `real` seed 1, scans 339–340 (a
 * stall over a turn and a drive, then a wide search waiting for its confirmation): 50° and 39°
 * off as kept; the scans kept on such chains made up 0.10–0.15° of the mean local rotation error
 * of the Intel `real` and `stall` runs.
 *
 * A kept scan whose chain is off by more than this search reaches may still have been found by
 * a verified wide search while it waited for the next scan to confirm it, and it lies one step
 * from the scan after it. So, newest first, a scan the chain's search does not place is searched
 * again from its wide-search place and from the pose of the scan after it (the clear match, or
 * the kept scan just placed), and taken there when that scan agrees with it: joined at the two
 * poses, neither looks through surfaces the other sees (scan-consistency.ts). The next scan may
 * confirm the wait by another hypothesis (the odometry's motion since the anchor) without taking
 * the wide search's place, and then nothing moved it: Intel `real` seed 1, scan 339, found at
 * 0.98 and kept 44° off its place until the nineteenth round.
 */
import { angleDiff } from '../../core/angle.js';
import type { Pose2 } from '../../core/pose.js';
import { ROBUST_MIN_ROTATION, ROBUST_MIN_TRANSLATION } from './map-opinion.js';
import { matchLocal, type MatchParams, type MatchResult } from './match.js';
import { agree, type PreviousScan } from './scan-consistency.js';
import type { Submap } from './submap.js';
import type { KeptScan, Trajectory } from './trajectory.js';

/** A kept scan moves only onto a clear match that mostly sees mapped cells. */
const MIN_OVERLAP = 0.5;
/**
 * Searched as widely as the match stage's retry (a chain the engine has just found wrong is off
 * by more than the ordinary window: scan 339 above was 50° off), up to a quarter turn.
 */
const WIDEN = 2.5;
const MAX_ANGULAR = Math.PI / 2;

/**
 * Matches the scans kept since the last call against `target` and moves those the map places
 * clearly; returns how many moved. `matched`: the scan that just matched clearly (its pose in
 * the local frame, its points), the first witness for the starts other than the chain's.
 */
export function placeKeptScans(traj: Trajectory, target: Submap | null | undefined, P: MatchParams, matched?: PreviousScan): number {
  const kept = traj.takeUnplaced();
  if (!target?.grid) return 0;
  const grid = target.grid;
  const window = { linear: P.searchLinear * WIDEN, angular: Math.min(MAX_ANGULAR, P.searchAngular * WIDEN) };
  const prior = { translation: P.priorTranslationWeightNoOdom, rotation: P.priorRotationWeightNoOdom };
  const clear = (r: MatchResult | null): r is MatchResult => r !== null && r.score >= P.quickMatchScore && r.overlap >= MIN_OVERLAP;
  const search = (k: KeptScan, from: Pose2) => matchLocal(grid, k.points, { predicted: from, window, prior, tryQuick: false }, P);
  let placed = 0;
  // Newest first: each scan placed is the witness for the one before it.
  let witness = matched;
  for (const k of [...kept].reverse()) {
    const from = traj.scanLocal(k.scan);
    let r = search(k, from);
    if (!clear(r) && witness) {
      const w = witness;
      const starts = [k.found, w.pose].filter((p): p is Pose2 => p !== undefined);
      r = null;
      for (const start of starts) {
        const f = search(k, start);
        if (clear(f) && agree({ pose: f.pose, points: k.points }, w) && (!r || f.score > r.score)) r = f;
      }
    }
    if (!clear(r)) continue;
    witness = { pose: r.pose, points: k.points };
    // Closer than the map's own scatter proves nothing (a slide along a corridor's free axis).
    if (Math.hypot(r.pose.x - from.x, r.pose.y - from.y) <= ROBUST_MIN_TRANSLATION && Math.abs(angleDiff(r.pose.theta, from.theta)) <= ROBUST_MIN_ROTATION) continue;
    traj.placeScan(k.scan, r.pose);
    placed++;
  }
  return placed;
}
