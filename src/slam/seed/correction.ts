import { wrapAngle } from '../../core/angle.js';
import type { Pose2 } from '../../core/pose.js';
import type { Scan } from '../../core/types.js';
import type { ScanFeatures } from '../features/extract.js';
import { allocCorrespondences, anisotropicPrior, evaluateObjective, solve3, type Correspondences, type PosePrior } from './objective.js';
import type { SeedSlamParams } from './params.js';
import { pointSegmentDistanceSq } from '../../core/segment.js';
import type { SegmentIndex } from './segment-index.js';

/**
 * Pose correction against the line map (thesis 6.4): from the odometry prediction, find the
 * pose (A, B, θ) minimising the summed squared distances between the measured points and the
 * map points the robot should see, by Newton–Raphson. Correspondences are recomputed from the
 * improving estimate a few times with a shrinking gate (iterative re-association; the thesis
 * computes them once), and each point gets a Cauchy robust weight, so clutter and wrong matches
 * pull less. Only points on the scan's wall segments are used.
 */

export interface CorrectionResult {
  pose: Pose2;
  ok: boolean;
  note?: string;
  matched: number;
  iterations: number;
  /** Final objective per matched point [m²]. */
  meanSquaredResidual: number;
}

function lineAngleDiff(a: number, b: number): number {
  let d = Math.abs(a - b) % Math.PI;
  if (d > Math.PI / 2) d = Math.PI - d;
  return d;
}

/** Correspondences reserved up front (a 360-beam scan's segment points fit; grows if not). */
const INITIAL_CORRESPONDENCES = 512;
/** Newton step halvings tried before giving up on a direction. */
const STEP_HALVINGS = 6;
/** A Newton step below this [m + rad] has converged; an association round that moved less is the last. */
const CONVERGED_STEP = 1e-6;
const CONVERGED_ROUND = 1e-5;

export class PoseCorrector {
  private corr: Correspondences = allocCorrespondences(INITIAL_CORRESPONDENCES);

  constructor(private readonly p: SeedSlamParams) {}

  /** Fills the correspondences for the scan's segment points seen from `pose`; returns their count. */
  associate(scan: Scan, f: ScanFeatures, index: SegmentIndex, pose: Pose2, gate: number): number {
    const p = this.p;
    let cap = 0;
    for (const s of f.segments) cap += s.last - s.first + 1;
    if (this.corr.w.length < cap) this.corr = allocCorrespondences(cap * 2);
    const c = this.corr;
    const cs = Math.cos(pose.theta), sn = Math.sin(pose.theta);
    const invS2 = 1 / (p.measurementSigmaM * p.measurementSigmaM);
    const rs2 = p.robustScaleM * p.robustScaleM;
    let n = 0;
    for (const s of f.segments) {
      const segTheta = s.theta + pose.theta;
      const sc = Math.cos(s.theta), ss = Math.sin(s.theta);
      for (let i = s.first; i <= s.last; i++) {
        const qx = f.points[2 * i]!, qy = f.points[2 * i + 1]!;
        if (Math.abs(sc * qx + ss * qy - s.rho) > p.gateEndM) continue; // not on this wall (merge gap)
        const wx = pose.x + cs * qx - sn * qy, wy = pose.y + sn * qx + cs * qy;
        let k = -1;
        let tx = 0, ty = 0;
        if (p.correspondence === 'raycast') {
          // The point's own direction: a deskewed point has left its beam's.
          const a = Math.atan2(qy, qx) + pose.theta;
          const r = Math.hypot(qx, qy);
          const hit = index.raycast(pose.x, pose.y, Math.cos(a), Math.sin(a), r + gate);
          if (!hit || Math.abs(hit.t - r) > gate) continue;
          const m = index.segment(hit.k);
          if (lineAngleDiff(m.theta, segTheta) > p.gateAngleRad) continue;
          k = hit.k;
          tx = pose.x + Math.cos(a) * hit.t;
          ty = pose.y + Math.sin(a) * hit.t;
        } else {
          let best = gate * gate;
          for (const j of index.near(wx, wy)) {
            const m = index.segment(j);
            if (lineAngleDiff(m.theta, segTheta) > p.gateAngleRad) continue;
            const d2 = pointSegmentDistanceSq(wx, wy, m.x1, m.y1, m.x2, m.y2);
            if (d2 < best) {
              best = d2;
              k = j;
            }
          }
          if (k < 0) continue;
          if (p.residual === 'point') {
            const m = index.segment(k);
            const dx = m.x2 - m.x1, dy = m.y2 - m.y1;
            const len2 = dx * dx + dy * dy;
            let t = len2 > 0 ? ((wx - m.x1) * dx + (wy - m.y1) * dy) / len2 : 0;
            t = t < 0 ? 0 : t > 1 ? 1 : t;
            tx = m.x1 + t * dx;
            ty = m.y1 + t * dy;
          }
        }
        const m = index.segment(k);
        c.q[2 * n] = qx;
        c.q[2 * n + 1] = qy;
        let r2: number;
        if (p.residual === 'line') {
          const nx = Math.cos(m.theta), ny = Math.sin(m.theta);
          c.target[2 * n] = nx;
          c.target[2 * n + 1] = ny;
          c.rho[n] = m.rho;
          const r = nx * wx + ny * wy - m.rho;
          r2 = r * r;
        } else {
          c.target[2 * n] = tx;
          c.target[2 * n + 1] = ty;
          r2 = (wx - tx) * (wx - tx) + (wy - ty) * (wy - ty);
        }
        c.w[n] = invS2 / (1 + r2 / rs2);
        n++;
      }
    }
    c.n = n;
    return n;
  }

  /**
   * Corrects `predicted` (the odometry prediction) given the odometry motion since the last scan:
   * distance motionM, turn turnRad, and the heading of travel in the map frame.
   */
  correct(scan: Scan, f: ScanFeatures, index: SegmentIndex, predicted: Pose2, motionM: number, turnRad: number, travelHeading = predicted.theta, rotationShare = 1): CorrectionResult {
    const p = this.p;
    let prior: PosePrior | undefined;
    if (p.priorEnabled) {
      const along = p.priorBaseM + p.priorPerM * motionM;
      // rotationShare: how much worse than configured the odometry's rotation has been lately (≥ 1).
      const sth = p.priorBaseRad + rotationShare * (p.priorPerRad * Math.abs(turnRad) + p.priorRadPerM * motionM);
      // Sideways, a wheel can't slip: only the heading error swings the motion (≈ σθ·d/2).
      const across = p.priorBaseM + p.priorAcrossPerM * motionM + (sth * motionM) / 2;
      prior = anisotropicPrior(predicted.x, predicted.y, predicted.theta, travelHeading, along, across, sth);
    }
    let A = predicted.x, B = predicted.y, T = predicted.theta;
    let iterations = 0;
    let matched = 0;
    let value = 0;
    const R = Math.max(1, p.reassociations);
    for (let outer = 0; outer < R; outer++) {
      const gate = R === 1 ? p.gateEndM : p.gateStartM + ((p.gateEndM - p.gateStartM) * outer) / (R - 1);
      matched = this.associate(scan, f, index, { x: A, y: B, theta: T }, gate);
      if (matched < p.minMatchedPoints) {
        return { pose: predicted, ok: false, note: `too few matched points (${matched} < ${p.minMatchedPoints}): kept odometry`, matched, iterations, meanSquaredResidual: NaN };
      }
      let moved = 0;
      for (let it = 0; it < p.newtonIterations; it++) {
        iterations++;
        const ev = evaluateObjective(p.residual, this.corr, A, B, T, prior);
        value = ev.value;
        const step = solve3(ev.hess, [-ev.grad[0], -ev.grad[1], -ev.grad[2]]);
        if (!step) break;
        // Newton's step, halved until the objective goes down (the Hessian can be indefinite far away).
        let [sa, sb, st] = step;
        let accepted = false;
        for (let h = 0; h < STEP_HALVINGS; h++) {
          const v = evaluateObjective(p.residual, this.corr, A + sa, B + sb, T + st, prior).value;
          if (v <= value) {
            accepted = true;
            value = v;
            break;
          }
          sa /= 2; sb /= 2; st /= 2;
        }
        if (!accepted) break;
        A += sa; B += sb; T += st;
        const size = Math.hypot(sa, sb) + Math.abs(st);
        moved += size;
        if (size < CONVERGED_STEP) break;
      }
      if (outer > 0 && moved < CONVERGED_ROUND) break;
    }
    const pose = { x: A, y: B, theta: wrapAngle(T) };
    const dxy = Math.hypot(A - predicted.x, B - predicted.y);
    const dth = Math.abs(wrapAngle(T - predicted.theta));
    if (!(dxy <= p.maxCorrectionM) || !(dth <= p.maxCorrectionRad * rotationShare)) {
      return {
        pose: predicted, ok: false, matched, iterations, meanSquaredResidual: NaN,
        note: `correction beyond bound (${dxy.toFixed(2)} m, ${((dth * 180) / Math.PI).toFixed(1)}°): kept odometry`,
      };
    }
    return { pose, ok: true, matched, iterations, meanSquaredResidual: (value * p.measurementSigmaM * p.measurementSigmaM) / matched };
  }
}
