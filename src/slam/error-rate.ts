/**
 * How wrong odometry has been lately, per unit of motion: a rate c such that a step of motion m
 * (metres plus radians) errs by about c·m, learnt online from what the scans said. Both SLAM
 * engines use it for rotation, so a base that turns badly is steered by its scans (bench faults,
 * profile turn) while a good one keeps its firm prior.
 *
 * A residual is odometry error plus matching noise, and on small steps (a 5 Hz scanner at walking
 * pace: a few centimetres) the noise dominates; so the rate is fitted, not averaged: e² = s₀ + c²m²
 * by decayed least squares, s₀ the matching noise (not odometry's fault), c the rate. Residuals
 * are winsorised at a few σ of what the model expects: one slip widens it a little, a run of slips
 * a lot. The rate never drops below the configured one: a fit through few, similar steps puts
 * everything in s₀ and claims perfect odometry, and believing it bakes odometry's errors into the
 * map (ACES, GridSlam: revisit 4 cm → 2.7 m). So learning can only say "worse than assumed".
 */

/** Steps with less motion than this [m + rad] are not learnt from (a standstill says nothing of the rate). */
const MIN_LEARN_MOTION = 0.01;
/** The fit starts once this much decayed Σ m⁴ [(m + rad)⁴] is in: a few dozen 0.3 m steps, or a few hundred 5 cm ones. */
const MIN_FIT_M4 = 2e-4;
/** A residual counts at most this many σ of what the model expects (winsorised). */
const CLIP_SIGMAS = 3;
/** The learnt rate stays below this multiple of the configured one (beyond, odometry is not worth a prior). */
const MAX_RATE_SHARE = 12;
/** Normal equations this close to singular (relative) fall back to the fit through the origin. */
const SINGULAR = 1e-12;

export class ErrorRate {
  /** The learnt rate (≥ the configured one). */
  rate: number;
  /** Steps learnt from so far. */
  learnt = 0;
  /** Decayed sums of the fit e² = s₀ + c²m²: Σ1, Σm², Σm⁴, Σe², Σe²m². */
  private readonly S = new Float64Array(5);

  /**
   * configured: the rate assumed without evidence; decay: memory per learnt step (1 = never learn);
   * floor: the residual below which nothing is odometry's fault (a few millimetres or milliradians).
   */
  constructor(
    private readonly configured: number,
    private readonly decay: number,
    private readonly floor: number,
  ) {
    this.rate = configured;
  }

  /** Adds one residual e of a step of motion m and refits. */
  learn(m: number, e: number): void {
    if (!(m >= MIN_LEARN_MOTION) || !Number.isFinite(e) || this.decay >= 1) return;
    const S = this.S;
    const k = this.decay;
    const m2 = m * m;
    const expected2 = this.noise2() + this.rate * this.rate * m2;
    const e2 = Math.min(e * e, CLIP_SIGMAS * CLIP_SIGMAS * Math.max(expected2, this.floor * this.floor));
    S[0] = k * S[0]! + 1;
    S[1] = k * S[1]! + m2;
    S[2] = k * S[2]! + m2 * m2;
    S[3] = k * S[3]! + e2;
    S[4] = k * S[4]! + e2 * m2;
    this.learnt++;
    if (S[2]! < MIN_FIT_M4) return;
    const det = S[0]! * S[2]! - S[1]! * S[1]!;
    let c2 = S[4]! / S[2]!;
    if (det > SINGULAR * S[0]! * S[2]!) {
      const s0 = (S[2]! * S[3]! - S[1]! * S[4]!) / det;
      if (s0 > 0) c2 = (S[0]! * S[4]! - S[1]! * S[3]!) / det;
    }
    this.rate = Math.min(MAX_RATE_SHARE * this.configured, Math.max(this.configured, Math.sqrt(Math.max(0, c2))));
  }

  /** How much worse than configured odometry is now (1 = as assumed). */
  get share(): number {
    return this.rate / this.configured;
  }

  /** The fitted matching-noise variance s₀ (0 before any fit). */
  private noise2(): number {
    const S = this.S;
    const det = S[0]! * S[2]! - S[1]! * S[1]!;
    if (!(S[2]! >= MIN_FIT_M4) || !(det > SINGULAR * S[0]! * S[2]!)) return 0;
    return Math.max(0, (S[2]! * S[3]! - S[1]! * S[4]!) / det);
  }
}
