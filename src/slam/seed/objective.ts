/**
 * The least-squares objective of the thesis's pose correction (6.4), its gradient and Hessian
 * over the pose (A, B, θ), for Newton–Raphson.
 *
 * The thesis writes, for a map point (X, Y) the robot should see and the measured point
 * (x_r, y_r) in the robot frame,
 *   D = [(X−A)cos θ − (Y−B)sin θ − x_r]² + [(Y−B)cos θ − (X−A)sin θ − y_r]²,
 * but that matrix [[cos θ, −sin θ], [−sin θ, cos θ]] is not a rotation (its determinant is
 * cos 2θ): the world→robot transform is x_r = (X−A)cos θ + (Y−B)sin θ, y_r = −(X−A)sin θ + (Y−B)cos θ.
 * With it, D = ‖R(θ)ᵀ(W − T) − q‖² = ‖R(θ)q + T − W‖², which is what is implemented: the
 * squared distance between the measured point placed in the world by the pose and the map point
 * (see docs/seed-slam.md for the printed derivatives and their slips).
 *
 * Two residual kinds: 'point' (the thesis's: to the map point) and 'line' (to the map segment's
 * line: r = n·(R q + T) − ρ), which lets points slide along a wall and converges in far fewer
 * re-associations. An optional Gaussian prior keeps the pose near the odometry prediction in the
 * directions the scan does not constrain (a corridor's axis).
 */

export type ResidualKind = 'point' | 'line';

/** Correspondences, packed for hot loops: measured point (robot frame) → map target. */
export interface Correspondences {
  n: number;
  /** Measured points in the robot frame, [x0, y0, …]. */
  q: Float64Array;
  /** 'point': target points [X0, Y0, …]; 'line': unit normals [nx0, ny0, …]. */
  target: Float64Array;
  /** 'line' only: line offsets ρ_i (n·W = ρ on the line). */
  rho: Float64Array;
  /** Per-correspondence weights (robust weights; 1 = plain least squares). */
  w: Float64Array;
}

export function allocCorrespondences(capacity: number): Correspondences {
  return { n: 0, q: new Float64Array(2 * capacity), target: new Float64Array(2 * capacity), rho: new Float64Array(capacity), w: new Float64Array(capacity) };
}

export interface PosePrior {
  x: number;
  y: number;
  theta: number;
  /** Information matrix of the position [1/m²] (symmetric 2×2: xx, xy, yy) and of θ [1/rad²]. */
  infoXX: number;
  infoXY: number;
  infoYY: number;
  infoTheta: number;
}

/**
 * A prior with σ along the heading `heading` and σ across it (a differential drive slips along
 * its wheels far more than sideways).
 */
export function anisotropicPrior(x: number, y: number, theta: number, heading: number, sigmaAlongM: number, sigmaAcrossM: number, sigmaThetaRad: number): PosePrior {
  const c = Math.cos(heading), s = Math.sin(heading);
  const ia = 1 / (sigmaAlongM * sigmaAlongM), ic = 1 / (sigmaAcrossM * sigmaAcrossM);
  return { x, y, theta, infoXX: ia * c * c + ic * s * s, infoXY: (ia - ic) * c * s, infoYY: ia * s * s + ic * c * c, infoTheta: 1 / (sigmaThetaRad * sigmaThetaRad) };
}

export interface ObjectiveEval {
  value: number;
  /** ∂F/∂(A, B, θ). */
  grad: [number, number, number];
  /** Row-major 3×3 Hessian. */
  hess: number[];
}

/**
 * F(A, B, θ) = Σ w_i D_i (+ prior), with D_i as above, and its exact first and second
 * derivatives. `pose` = (A, B, θ): the robot position and heading in the map frame.
 */
export function evaluateObjective(kind: ResidualKind, c: Correspondences, A: number, B: number, th: number, prior?: PosePrior): ObjectiveEval {
  const cs = Math.cos(th), sn = Math.sin(th);
  let F = 0, gA = 0, gB = 0, gT = 0;
  let hAA = 0, hAB = 0, hBB = 0, hAT = 0, hBT = 0, hTT = 0;
  const { q, target, rho, w } = c;
  for (let i = 0; i < c.n; i++) {
    const qx = q[2 * i]!, qy = q[2 * i + 1]!;
    // R q and its derivative R' q (dR/dθ q); R'' q = −R q.
    const rx = cs * qx - sn * qy, ry = sn * qx + cs * qy;
    const dx = -ry, dy = rx;
    const wi = w[i]!;
    if (kind === 'point') {
      const ex = rx + A - target[2 * i]!, ey = ry + B - target[2 * i + 1]!;
      F += wi * (ex * ex + ey * ey);
      const ed = ex * dx + ey * dy;
      gA += 2 * wi * ex;
      gB += 2 * wi * ey;
      gT += 2 * wi * ed;
      hAA += 2 * wi;
      hBB += 2 * wi;
      hAT += 2 * wi * dx;
      hBT += 2 * wi * dy;
      hTT += 2 * wi * (dx * dx + dy * dy - (ex * rx + ey * ry));
    } else {
      const nx = target[2 * i]!, ny = target[2 * i + 1]!;
      const r = nx * (rx + A) + ny * (ry + B) - rho[i]!;
      const nd = nx * dx + ny * dy;
      F += wi * r * r;
      gA += 2 * wi * r * nx;
      gB += 2 * wi * r * ny;
      gT += 2 * wi * r * nd;
      hAA += 2 * wi * nx * nx;
      hAB += 2 * wi * nx * ny;
      hBB += 2 * wi * ny * ny;
      hAT += 2 * wi * nx * nd;
      hBT += 2 * wi * ny * nd;
      hTT += 2 * wi * (nd * nd - r * (nx * rx + ny * ry));
    }
  }
  if (prior) {
    const ex = A - prior.x, ey = B - prior.y;
    let et = th - prior.theta;
    et = Math.atan2(Math.sin(et), Math.cos(et));
    F += prior.infoXX * ex * ex + 2 * prior.infoXY * ex * ey + prior.infoYY * ey * ey + prior.infoTheta * et * et;
    gA += 2 * (prior.infoXX * ex + prior.infoXY * ey);
    gB += 2 * (prior.infoXY * ex + prior.infoYY * ey);
    gT += 2 * prior.infoTheta * et;
    hAA += 2 * prior.infoXX;
    hAB += 2 * prior.infoXY;
    hBB += 2 * prior.infoYY;
    hTT += 2 * prior.infoTheta;
  }
  return { value: F, grad: [gA, gB, gT], hess: [hAA, hAB, hAT, hAB, hBB, hBT, hAT, hBT, hTT] };
}

/** A determinant below this share of the diagonal product counts as singular (float64 precision). */
const SINGULAR_SHARE = 1e-12;
/** Keeps the singularity scale positive when the diagonal product is zero. */
const TINY = 1e-300;

/** Solves the 3×3 system H x = b (Cramer); null when H is singular. */
export function solve3(h: number[], b: [number, number, number]): [number, number, number] | null {
  const [a, bb, c, d, e, f, g, hh, i] = h as [number, number, number, number, number, number, number, number, number];
  const det = a * (e * i - f * hh) - bb * (d * i - f * g) + c * (d * hh - e * g);
  const scale = Math.abs(a * e * i) + TINY;
  if (!Number.isFinite(det) || Math.abs(det) < SINGULAR_SHARE * scale) return null;
  const x = (b[0] * (e * i - f * hh) - bb * (b[1] * i - f * b[2]) + c * (b[1] * hh - e * b[2])) / det;
  const y = (a * (b[1] * i - f * b[2]) - b[0] * (d * i - f * g) + c * (d * b[2] - b[1] * g)) / det;
  const z = (a * (e * b[2] - b[1] * hh) - bb * (d * b[2] - b[1] * g) + b[0] * (d * hh - e * g)) / det;
  return [x, y, z];
}
