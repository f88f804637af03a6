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
 */
import { angleDiff } from '../../core/angle.js';
import { ROBUST_MIN_ROTATION, ROBUST_MIN_TRANSLATION } from './map-opinion.js';
import { matchLocal, type MatchParams } from './match.js';
import type { Submap } from './submap.js';
import type { Trajectory } from './trajectory.js';

/** A kept scan moves only onto a clear match that mostly sees mapped cells. */
const MIN_OVERLAP = 0.5;
/**
 * Searched as widely as the match stage's retry (a chain the engine has just found wrong is off
 * by more than the ordinary window: scan 339 above was 50° off), up to a quarter turn.
 */
const WIDEN = 2.5;
const MAX_ANGULAR = Math.PI / 2;

/** Matches the scans kept since the last call against `target` and moves those the map places clearly; returns how many moved. */
export function placeKeptScans(traj: Trajectory, target: Submap | null | undefined, P: MatchParams): number {
  const kept = traj.takeUnplaced();
  if (!target?.grid) return 0;
  const window = { linear: P.searchLinear * WIDEN, angular: Math.min(MAX_ANGULAR, P.searchAngular * WIDEN) };
  const prior = { translation: P.priorTranslationWeightNoOdom, rotation: P.priorRotationWeightNoOdom };
  let placed = 0;
  for (const k of kept) {
    const from = traj.scanLocal(k.scan);
    const r = matchLocal(target.grid, k.points, { predicted: from, window, prior, tryQuick: false }, P);
    if (!r || r.score < P.quickMatchScore || r.overlap < MIN_OVERLAP) continue;
    // Closer than the map's own scatter proves nothing (a slide along a corridor's free axis).
    if (Math.hypot(r.pose.x - from.x, r.pose.y - from.y) <= ROBUST_MIN_TRANSLATION && Math.abs(angleDiff(r.pose.theta, from.theta)) <= ROBUST_MIN_ROTATION) continue;
    traj.placeScan(k.scan, r.pose);
    placed++;
  }
  return placed;
}
