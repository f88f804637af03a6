/** Points along a polyline every `step` of each segment (both ends included): for checking a path's clearance everywhere, not only at its vertices. */
import type { Point2 } from '../../src/core/pose.js';

export function* pathSamples(path: readonly Point2[], step = 0.02): Generator<Point2> {
  for (let k = 1; k < path.length; k++) {
    const a = path[k - 1]!;
    const b = path[k]!;
    for (let t = 0; t <= 1; t += step) yield { x: a.x + (b.x - a.x) * t, y: a.y + (b.y - a.y) * t };
  }
}
