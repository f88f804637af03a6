/**
 * Scan-to-map refinement by Gauss-Newton on the bilinearly interpolated occupancy field
 * (Kohlbrecher et al. 2011, "Hector SLAM"), with Cartographer-style priors that hold the
 * pose where the map says nothing (a corridor's long axis).
 *
 * cost(ξ) = (1/N) Σ (1 − M(T_ξ p_k))² + wT |t − c(θ)|² + wR (θ − θ0)²
 *
 * where c(θ) = t0, or with a pivot p (where the odometry step behind the prior began) t0 turned
 * about p by (θ − θ0)/2: a robot that turned while driving sent its travel along its mean heading,
 * so a step whose turn the odometry misjudged by e went out e/2 off (the corrupter's model, and a
 * random walk's mean given its end). Without it a badly turning base pulls every long step
 * sideways by d·e/2 (ACES `turn`: 1 m steps, σ_e ≈ 0.25 rad, 12 cm against the prior's 5 cm σ).
 */
import type { Pose2 } from '../../core/pose.js';
import { sampleBilinear, type MatchGrid } from './match-grid.js';

export interface GaussNewtonResult {
  pose: Pose2;
  /** Mean interpolated map value at the matched points (0..1). */
  score: number;
  /**
   * Among the points on observed cells, the share touching an occupied cell: a scan looking
   * into new space is not a bad match, a scan whose points sit in known free space is.
   */
  knownScore: number;
  /** Fraction of the points that land on observed cells. */
  overlap: number;
  /**
   * (1/N) JᵀJ of the map term at the result, row-major 3×3: how well the map pins each
   * direction. Its translation block's smallest eigenvalue is small in a corridor.
   */
  information: Float64Array;
  iterations: number;
}


/**
 * Where the translation prior pulls at heading th (out[0..1]) and its derivative in θ (out[2..3]):
 * the prior's translation turned about the pivot by half the heading's change, or, with a σ, by
 * at most half of PIVOT_SIGMAS·σ (a smooth tanh cap).
 */
function target(prior: Pose2, pivot: Pivot | undefined, th: number, out: Float64Array): void {
  if (!pivot) {
    out[0] = prior.x;
    out[1] = prior.y;
    out[2] = 0;
    out[3] = 0;
    return;
  }
  let h = (th - prior.theta) / 2;
  let dh = 0.5;
  if (pivot.sigma !== undefined) {
    // A σ of 0 (or NaN) allows no turn: the travel stays where the odometry put it.
    const L = pivot.sigma > 0 ? (PIVOT_SIGMAS * pivot.sigma) / 2 : 0;
    const t = L > 0 ? Math.tanh((th - prior.theta) / (2 * L)) : 0;
    h = L * t;
    dh = L > 0 ? (1 - t * t) / 2 : 0;
  }
  const c = Math.cos(h);
  const s = Math.sin(h);
  const vx = prior.x - pivot.x;
  const vy = prior.y - pivot.y;
  const rx = c * vx - s * vy;
  const ry = s * vx + c * vy;
  out[0] = pivot.x + rx;
  out[1] = pivot.y + ry;
  // ∂c/∂θ: the turned lever, perpendicular to it, times ∂h/∂θ.
  out[2] = -ry * dh;
  out[3] = rx * dh;
}

const tgt = new Float64Array(4);

/**
 * Two buffers of (M, ∂M/∂x, ∂M/∂y) per point: the pose's samples, kept by the cost so the next
 * linearisation (at the pose the line search accepted) and the final quality need not sample again.
 */
let samplesAt = new Float64Array(0);
let samplesTried = new Float64Array(0);

function ensureSamples(n: number): void {
  if (samplesAt.length >= 3 * n) return;
  samplesAt = new Float64Array(3 * n);
  samplesTried = new Float64Array(3 * n);
}

function cost(g: MatchGrid, pts: Float64Array, x: number, y: number, th: number, prior: Pose2, pivot: Pivot | undefined, wT: number, wR: number, out: Float64Array): number {
  const n = pts.length >> 1;
  sampleBilinear(g, pts, x, y, th, out);
  let sum = 0;
  for (let k = 0; k < n; k++) {
    const r = 1 - out[3 * k]!;
    sum += r * r;
  }
  target(prior, pivot, th, tgt);
  const dx = x - tgt[0]!;
  const dy = y - tgt[1]!;
  const dth = th - prior.theta;
  return sum / Math.max(1, n) + wT * (dx * dx + dy * dy) + wR * dth * dth;
}

/**
 * Where the odometry motion behind a prior began [m]. With `sigma` (the motion's expected rotation
 * error [rad]) the travel turns with the heading only up to PIVOT_SIGMAS·σ of change: set for the
 * motion since the anchor, which spans several steps (see predict.ts).
 */
export interface Pivot {
  x: number;
  y: number;
  sigma?: number;
}

/** A capped pivot turns the travel with at most this many σ of heading change. */
const PIVOT_SIGMAS = 3;

export interface GaussNewtonOptions {
  /** Where the priors pull (usually the prediction). */
  prior: Pose2;
  /** Where the odometry step behind the prior began: its translation then turns with θ (see cost). */
  pivot?: Pivot;
  /** Prior weights wT [1/m²], wR [1/rad²], in units of the mean squared map residual. */
  translationWeight: number;
  rotationWeight: number;
  /** Iteration cap (each iteration is one linearisation and a short line search). */
  iterations: number;
}

/** Step halvings tried per iteration before giving up on a descent direction. */
const LINE_SEARCH_TRIES = 4;
/** Converged once a step moves less than this [m] (summed x + y) and [rad]: far below a cell. */
const CONVERGED_STEP = 1e-5;

/** Refines `init` so the points (robot frame, packed [x, y, …]) land on occupied cells. */
export function gaussNewtonMatch(g: MatchGrid, pts: Float64Array, init: Pose2, o: GaussNewtonOptions): GaussNewtonResult {
  const { prior, pivot, translationWeight: wT, rotationWeight: wR, iterations: maxIterations } = o;
  const n = pts.length >> 1;
  let x = init.x;
  let y = init.y;
  // Keep θ unwrapped next to the prior so the prior term is a plain difference.
  let th = prior.theta + wrapPi(init.theta - prior.theta);
  ensureSamples(n);
  let current = cost(g, pts, x, y, th, prior, pivot, wT, wR, samplesAt);
  const info = new Float64Array(9);
  let it = 0;
  for (; it < maxIterations; it++) {
    const c = Math.cos(th);
    const s = Math.sin(th);
    let h00 = 0, h01 = 0, h02 = 0, h11 = 0, h12 = 0, h22 = 0;
    let b0 = 0, b1 = 0, b2 = 0;
    for (let k = 0; k < n; k++) {
      const px = pts[2 * k]!;
      const py = pts[2 * k + 1]!;
      const m = samplesAt[3 * k]!;
      const gx = samplesAt[3 * k + 1]!;
      const gy = samplesAt[3 * k + 2]!;
      const r = 1 - m;
      // ∂r/∂ξ = −∇M · ∂(T p)/∂ξ; the sign cancels in JᵀJ and flips the gradient below.
      const jth = gx * (-s * px - c * py) + gy * (c * px - s * py);
      h00 += gx * gx;
      h01 += gx * gy;
      h02 += gx * jth;
      h11 += gy * gy;
      h12 += gy * jth;
      h22 += jth * jth;
      b0 += gx * r;
      b1 += gy * r;
      b2 += jth * r;
    }
    const inv = 1 / Math.max(1, n);
    info[0] = h00 * inv; info[1] = h01 * inv; info[2] = h02 * inv;
    info[3] = h01 * inv; info[4] = h11 * inv; info[5] = h12 * inv;
    info[6] = h02 * inv; info[7] = h12 * inv; info[8] = h22 * inv;
    // Normal equations H Δ = −∇cost/2, with ∇(data)/2 = −(1/N) Σ ∇M r.
    // The translation prior's residual t − c(θ) has Jacobian [I | −q], q = ∂c/∂θ.
    target(prior, pivot, th, tgt);
    const q0 = tgt[2]!, q1 = tgt[3]!;
    const e0 = x - tgt[0]!, e1 = y - tgt[1]!;
    const a00 = h00 * inv + wT, a01 = h01 * inv, a02 = h02 * inv - wT * q0;
    const a11 = h11 * inv + wT, a12 = h12 * inv - wT * q1, a22 = h22 * inv + wR + wT * (q0 * q0 + q1 * q1);
    const r0 = b0 * inv - wT * e0;
    const r1 = b1 * inv - wT * e1;
    const r2 = b2 * inv + wT * (q0 * e0 + q1 * e1) - wR * (th - prior.theta);
    const d = solve3(a00, a01, a02, a11, a12, a22, r0, r1, r2);
    if (!d) break;
    let step = 1;
    let accepted = false;
    for (let tries = 0; tries < LINE_SEARCH_TRIES; tries++) {
      const nx = x + step * d[0]!;
      const ny = y + step * d[1]!;
      const nth = th + step * d[2]!;
      const nc = cost(g, pts, nx, ny, nth, prior, pivot, wT, wR, samplesTried);
      if (nc <= current) {
        const kept = samplesAt;
        samplesAt = samplesTried;
        samplesTried = kept;
        x = nx;
        y = ny;
        th = nth;
        current = nc;
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    if (!accepted) break;
    if (Math.abs(step * d[0]!) + Math.abs(step * d[1]!) < CONVERGED_STEP && Math.abs(step * d[2]!) < CONVERGED_STEP) {
      it++;
      break;
    }
  }
  const q = qualityAt(g, pts, x, y, th, samplesAt);
  return { pose: { x, y, theta: wrapPi(th) }, score: q.score, knownScore: q.knownScore, overlap: q.overlap, information: info, iterations: it };
}

/** Field value of a cell counted as wall by the match quality (p > 0.5). */
const WALL_VALUE = 0.5;

/**
 * Match quality of the points at a pose: mean value, the share of points on observed cells
 * (overlap), and among those the share that touch an occupied cell (p > WALL_VALUE in the
 * 2×2 interpolation neighbourhood): the knownScore. A scan that matches puts nearly all its
 * points on walls; a wrong pose puts them in space the map knows is free. `samples`: the
 * points' samples at that pose (sampleBilinear), when the caller has them.
 */
export function qualityAt(g: MatchGrid, pts: Float64Array, x: number, y: number, th: number, samples?: Float64Array): { score: number; knownScore: number; overlap: number } {
  const n = pts.length >> 1;
  const c = Math.cos(th);
  const s = Math.sin(th);
  const unknown = Math.fround(g.outside);
  const inv = 1 / g.resolution;
  const w = g.width;
  const h = g.height;
  const vals = g.values;
  const seenArr = g.seen;
  let at = samples;
  if (!at) {
    at = new Float64Array(3 * n);
    sampleBilinear(g, pts, x, y, th, at);
  }
  let sum = 0;
  let known = 0;
  let onWall = 0;
  for (let k = 0; k < n; k++) {
    const px = pts[2 * k]!;
    const py = pts[2 * k + 1]!;
    const wx = x + c * px - s * py;
    const wy = y + s * px + c * py;
    sum += at[3 * k]!;
    const u = (wx - g.originX) * inv - 0.5;
    const v = (wy - g.originY) * inv - 0.5;
    const i0 = Math.floor(u);
    const j0 = Math.floor(v);
    let seen = false;
    let occ = false;
    for (let dj = 0; dj < 2; dj++) {
      const j = j0 + dj;
      if (j < 0 || j >= h) continue;
      for (let di = 0; di < 2; di++) {
        const i = i0 + di;
        if (i < 0 || i >= w) continue;
        const val = vals[j * w + i]!;
        const wasSeen = seenArr ? seenArr[j * w + i] === seenArr[j * w + i] : val !== unknown;
        if (wasSeen) {
          seen = true;
          if (val > WALL_VALUE) occ = true;
        }
      }
    }
    if (seen) {
      known++;
      if (occ) onWall++;
    }
  }
  return { score: n > 0 ? sum / n : 0, knownScore: known > 0 ? onWall / known : 0, overlap: n > 0 ? known / n : 0 };
}

function wrapPi(a: number): number {
  return a - 2 * Math.PI * Math.floor((a + Math.PI) / (2 * Math.PI));
}

/** Determinants below this are singular (a Hessian that small has no direction the points pin). */
const SINGULAR_DET = 1e-300;

/** Solves the symmetric 3×3 system; null when singular. */
export function solve3(
  a00: number, a01: number, a02: number, a11: number, a12: number, a22: number,
  b0: number, b1: number, b2: number,
): Float64Array | null {
  const c00 = a11 * a22 - a12 * a12;
  const c01 = a02 * a12 - a01 * a22;
  const c02 = a01 * a12 - a02 * a11;
  const det = a00 * c00 + a01 * c01 + a02 * c02;
  if (!(Math.abs(det) > SINGULAR_DET)) return null;
  const c11 = a00 * a22 - a02 * a02;
  const c12 = a01 * a02 - a00 * a12;
  const c22 = a00 * a11 - a01 * a01;
  const id = 1 / det;
  const out = new Float64Array(3);
  out[0] = (c00 * b0 + c01 * b1 + c02 * b2) * id;
  out[1] = (c01 * b0 + c11 * b1 + c12 * b2) * id;
  out[2] = (c02 * b0 + c12 * b1 + c22 * b2) * id;
  return out;
}

/** Smallest eigenvalue of the symmetric 2×2 translation block of a 3×3 information matrix. */
export function minTranslationEigen(info: Float64Array): number {
  const a = info[0]!;
  const b = info[1]!;
  const d = info[4]!;
  const tr = a + d;
  const disc = Math.sqrt(Math.max(0, ((a - d) * (a - d)) / 4 + b * b));
  return tr / 2 - disc;
}
