/** Is the path ahead blocked by what the robot sees now? (GridPlanner's reason to replan at once.) */
import { transformPointsInPlace, type Point2, type Pose2 } from '../core/pose.js';
import { pointSegmentDistanceSq } from '../core/segment.js';
import { scanToPoints, type Scan } from '../core/types.js';

/** True when a return of `scan` lies within `radius` of the next `lookahead` metres of `path` from `segment` on. */
export function pathBlocked(pose: Pose2, scan: Scan, path: readonly Point2[], segment: number, radius: number, lookahead: number): boolean {
  if (path.length < 2) return false;
  // The stretch of path ahead, as segments.
  const segs: number[] = [];
  let left = lookahead;
  let prev: Point2 = { x: pose.x, y: pose.y };
  for (let k = Math.max(1, segment + 1); k < path.length && left > 0; k++) {
    const p = path[k]!;
    const l = Math.hypot(p.x - prev.x, p.y - prev.y);
    const u = Math.min(1, left / Math.max(l, 1e-9));
    segs.push(prev.x, prev.y, prev.x + (p.x - prev.x) * u, prev.y + (p.y - prev.y) * u);
    left -= l;
    prev = p;
  }
  const pts = transformPointsInPlace(pose, scanToPoints(scan, lookahead + radius));
  const r2 = radius * radius;
  for (let i = 0; i < pts.length; i += 2) {
    const x = pts[i]!;
    const y = pts[i + 1]!;
    for (let k = 0; k < segs.length; k += 4) {
      if (pointSegmentDistanceSq(x, y, segs[k]!, segs[k + 1]!, segs[k + 2]!, segs[k + 3]!) < r2) return true;
    }
  }
  return false;
}
