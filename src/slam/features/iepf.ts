/**
 * Iterative end-point fit (thesis 6.2.2; Ramer–Douglas–Peucker split): the line through the first
 * and last points of a run; if the farthest point lies beyond thresholdM of it, split there and
 * repeat on both halves. Segments share their end points inside a run (thesis: "el final de un
 * segmento coincidirá con el inicio del siguiente").
 */

/**
 * Returns the sorted indices of the break points of points [start, end) (packed [x0, y0, …]),
 * including start and end − 1: consecutive pairs are the segments. thresholdM [m].
 */
export function iterativeEndPointFit(xy: Float64Array, thresholdM: number, start = 0, end = xy.length / 2): number[] {
  if (end - start < 2) return end - start === 1 ? [start] : [];
  const breaks = [start, end - 1];
  const stack: number[] = [start, end - 1];
  while (stack.length) {
    const b = stack.pop()!;
    const a = stack.pop()!;
    if (b - a < 2) continue;
    const ax = xy[2 * a]!, ay = xy[2 * a + 1]!;
    const dx = xy[2 * b]! - ax, dy = xy[2 * b + 1]! - ay;
    const len = Math.hypot(dx, dy);
    let best = -1;
    let bestD = thresholdM;
    for (let i = a + 1; i < b; i++) {
      const px = xy[2 * i]! - ax, py = xy[2 * i + 1]! - ay;
      // Distance to the line a–b (to point a when a and b coincide).
      const d = len > 0 ? Math.abs(dx * py - dy * px) / len : Math.hypot(px, py);
      if (d > bestD) {
        bestD = d;
        best = i;
      }
    }
    if (best >= 0) {
      breaks.push(best);
      stack.push(a, best, best, b);
    }
  }
  return breaks.sort((u, v) => u - v);
}
