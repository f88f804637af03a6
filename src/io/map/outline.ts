/**
 * The outline of a set of occupied grid cells as wall segments, in grid units (cells).
 *
 * Every cell edge between an occupied and a not-occupied cell is a boundary edge, directed
 * so the occupied cell is on its left; following them gives closed loops around each
 * occupied region (and around each hole in one). A loop keeps only its corners, so a
 * straight wall of any length is one segment per side, and is then simplified
 * (Douglas–Peucker, `tolerance` cells, default 1): a slanted wall's staircase, whose corners
 * zig-zag half a cell either side of the wall, becomes a few slanted segments along it
 * instead of two segments per cell; a bump of one cell on a wall goes too. Loops stay
 * closed, so no ray slips through a wall the cells drew.
 */

/** Outgoing edge directions of a vertex, one bit each. */
const PX = 1;
const NX = 2;
const PY = 4;
const NY = 8;

export function traceOutline(occupied: Uint8Array, width: number, height: number, tolerance = 1): [number, number, number, number][] {
  const W = width + 1;
  const at = (c: number, r: number): boolean => c >= 0 && r >= 0 && c < width && r < height && occupied[r * width + c] === 1;
  // out[v]: bits of the boundary edges leaving vertex v = (x, y), v = y·W + x.
  const out = new Uint8Array(W * (height + 1));
  for (let r = 0; r <= height; r++) {
    for (let c = 0; c < width; c++) {
      const above = at(c, r);
      const below = at(c, r - 1);
      if (above && !below) out[r * W + c]! |= PX; // (c, r) → (c + 1, r), occupied on the left (+y)
      else if (below && !above) out[r * W + c + 1]! |= NX; // (c + 1, r) → (c, r)
    }
  }
  for (let c = 0; c <= width; c++) {
    for (let r = 0; r < height; r++) {
      const left = at(c - 1, r);
      const right = at(c, r);
      if (left && !right) out[r * W + c]! |= PY; // (c, r) → (c, r + 1), occupied on the left (−x)
      else if (right && !left) out[(r + 1) * W + c]! |= NY; // (c, r + 1) → (c, r)
    }
  }
  const segments: [number, number, number, number][] = [];
  const xs: number[] = [];
  const ys: number[] = [];
  for (let start = 0; start < out.length; start++) {
    while (out[start]) {
      // Follow one loop from `start`, keeping its corners.
      xs.length = 0;
      ys.length = 0;
      let v = start;
      let dir = 0;
      for (;;) {
        const bits = out[v]!;
        if (!bits) break; // back at the start
        const next = pickDirection(bits, dir);
        out[v] = bits & ~next;
        if (next !== dir) {
          xs.push(v % W);
          ys.push(Math.floor(v / W));
        }
        dir = next;
        v += next === PX ? 1 : next === NX ? -1 : next === PY ? W : -W;
      }
      // The first corner may be a straight continuation of the last edge.
      if (xs.length > 2) {
        const n = xs.length;
        const straight = (xs[n - 1] === xs[0] && xs[0] === xs[1]) || (ys[n - 1] === ys[0] && ys[0] === ys[1]);
        if (straight) {
          xs.shift();
          ys.shift();
        }
      }
      emitLoop(xs, ys, tolerance, segments);
    }
  }
  return segments;
}

/**
 * At a vertex with two outgoing edges (two occupied cells touching only at a corner), turn
 * right of the incoming direction: the loop crosses over to the other cell, so a diagonal
 * chain of cells (how a slanted wall rasterises) is one loop that simplifies to a slanted
 * wall, not a row of separate squares.
 */
function pickDirection(bits: number, incoming: number): number {
  if ((bits & (bits - 1)) === 0) return bits;
  const right = incoming === PX ? NY : incoming === NY ? NX : incoming === NX ? PY : PX;
  return bits & right ? right : bits & ~right & -(bits & ~right);
}

/** Segments of the closed polygon (xs, ys), simplified to within `tol`. */
function emitLoop(xs: number[], ys: number[], tol: number, out: [number, number, number, number][]): void {
  const n = xs.length;
  if (n < 2) return;
  let keep: number[];
  if (tol <= 0 || n <= 4) keep = [...Array(n).keys()];
  else {
    // Split the loop at the corner farthest from corner 0, simplify both halves.
    let far = 0;
    let best = -1;
    for (let i = 1; i < n; i++) {
      const d = (xs[i]! - xs[0]!) ** 2 + (ys[i]! - ys[0]!) ** 2;
      if (d > best) {
        best = d;
        far = i;
      }
    }
    const a = simplify(xs, ys, 0, far, tol);
    const b = simplify(xs, ys, far, n, tol);
    keep = [...a.slice(0, -1), ...b.slice(0, -1)];
  }
  for (let k = 0; k < keep.length; k++) {
    const i = keep[k]!;
    const j = keep[(k + 1) % keep.length]!;
    out.push([xs[i]!, ys[i]!, xs[j]!, ys[j]!]);
  }
}

/** Douglas–Peucker over corners lo..hi (hi may be n: corner 0 again), iterative; returns kept indices. */
function simplify(xs: number[], ys: number[], lo: number, hi: number, tol: number): number[] {
  const n = xs.length;
  const X = (i: number): number => xs[i % n]!;
  const Y = (i: number): number => ys[i % n]!;
  const keep = new Uint8Array(hi - lo + 1);
  keep[0] = 1;
  keep[hi - lo] = 1;
  const stack: [number, number][] = [[lo, hi]];
  while (stack.length) {
    const [a, b] = stack.pop()!;
    const dx = X(b) - X(a);
    const dy = Y(b) - Y(a);
    const len = Math.hypot(dx, dy);
    let worst = -1;
    let at = -1;
    for (let i = a + 1; i < b; i++) {
      const d = len > 0 ? Math.abs(dx * (Y(i) - Y(a)) - dy * (X(i) - X(a))) / len : Math.hypot(X(i) - X(a), Y(i) - Y(a));
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (at >= 0 && worst > tol) {
      keep[at - lo] = 1;
      stack.push([a, at], [at, b]);
    }
  }
  const idx: number[] = [];
  for (let i = lo; i <= hi; i++) if (keep[i - lo]) idx.push(i % n);
  return idx;
}
