/**
 * Total least-squares line fit (orthogonal regression) from point moments. Moments add, so
 * merging two segments' point sets is adding their moments. The line is in normal form
 * x·cos θ + y·sin θ = ρ with ρ ≥ 0 (thesis 6.3.1's polar form, computed without the slope
 * y = m·x + a the thesis uses, which fails on vertical walls).
 */

export interface Moments {
  n: number;
  sx: number;
  sy: number;
  sxx: number;
  sxy: number;
  syy: number;
}

export function emptyMoments(): Moments {
  return { n: 0, sx: 0, sy: 0, sxx: 0, sxy: 0, syy: 0 };
}

export function addPoints(m: Moments, xy: Float64Array, start: number, end: number): Moments {
  for (let i = start; i < end; i++) {
    const x = xy[2 * i]!, y = xy[2 * i + 1]!;
    m.n++; m.sx += x; m.sy += y; m.sxx += x * x; m.sxy += x * y; m.syy += y * y;
  }
  return m;
}

export function sumMoments(a: Moments, b: Moments): Moments {
  return { n: a.n + b.n, sx: a.sx + b.sx, sy: a.sy + b.sy, sxx: a.sxx + b.sxx, sxy: a.sxy + b.sxy, syy: a.syy + b.syy };
}

export interface LineFit {
  /** Normal direction [rad]. */
  theta: number;
  /** Distance from the origin [m], ≥ 0. */
  rho: number;
  /** Centroid. */
  cx: number;
  cy: number;
  /** RMS orthogonal distance of the points to the line [m]. */
  rms: number;
}

/** Normal form with ρ ≥ 0 (θ flipped by π when needed), θ in (−π, π]. */
export function normalForm(theta: number, rho: number): { theta: number; rho: number } {
  let t = theta, r = rho;
  if (r < 0) {
    r = -r;
    t += Math.PI;
  }
  t = Math.atan2(Math.sin(t), Math.cos(t));
  return { theta: t, rho: r };
}

export function fitLine(m: Moments): LineFit {
  const cx = m.sx / m.n, cy = m.sy / m.n;
  const vxx = m.sxx / m.n - cx * cx;
  const vyy = m.syy / m.n - cy * cy;
  const vxy = m.sxy / m.n - cx * cy;
  // Direction of least variance: the normal. Angle of the principal axis is ½·atan2(2vxy, vxx − vyy).
  const dir = 0.5 * Math.atan2(2 * vxy, vxx - vyy);
  const nt = dir + Math.PI / 2;
  const c = Math.cos(nt), s = Math.sin(nt);
  const minVar = Math.max(0, c * c * vxx + 2 * c * s * vxy + s * s * vyy);
  const { theta, rho } = normalForm(nt, c * cx + s * cy);
  return { theta, rho, cx, cy, rms: Math.sqrt(minVar) };
}

/** Orthogonal projection of (x, y) onto the line (θ, ρ). */
export function projectOntoLine(theta: number, rho: number, x: number, y: number): { x: number; y: number } {
  const c = Math.cos(theta), s = Math.sin(theta);
  const d = c * x + s * y - rho;
  return { x: x - d * c, y: y - d * s };
}
