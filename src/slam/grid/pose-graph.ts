/**
 * SE(2) pose-graph optimisation (Grisetti et al. 2010, "A tutorial on graph-based SLAM"):
 * Levenberg–Marquardt over all node poses, each edge a relative pose measurement with a
 * diagonal information matrix, loop edges under a Huber kernel so one bad closure cannot
 * drag the whole map. The linear systems are solved by the block sparse Cholesky.
 */
import type { Pose2 } from '../../core/pose.js';
import { BlockCholesky } from './sparse-cholesky.js';

export interface PoseEdge {
  from: number;
  to: number;
  /** Measured pose of `to` in the frame of `from`. */
  z: Pose2;
  /** Diagonal information (1/σ²) for x, y [1/m²] and θ [1/rad²]. */
  infoXY: number;
  infoTheta: number;
  /**
   * Full information of the error (row-major 3×3, error frame: `to`'s predicted pose), replacing
   * the diagonal one: a scan match pins a corridor's walls but not its axis.
   */
  info?: Float64Array;
  /** Huber threshold on the whitened error (in σ); 0 = plain least squares. */
  huber: number;
  kind: 'odom' | 'loop' | 'weak';
  /** Disabled edges are kept for the record but do not act. */
  enabled: boolean;
}

export interface OptimizeResult {
  iterations: number;
  initialCost: number;
  finalCost: number;
}

/** Levenberg–Marquardt damping: start nearly Gauss-Newton, ×/÷ 10 on a failed / successful step, within these bounds. */
const LM_INITIAL_LAMBDA = 1e-4;
const LM_LAMBDA_FACTOR = 10;
const LM_MIN_LAMBDA = 1e-9;
/** Damping this large means no step lowers the cost any more: give up. */
const LM_MAX_LAMBDA = 1e6;
/** Converged below this step [m], [rad] (0.1 mm / 0.006°) or this relative cost decrease. */
const CONVERGED_STEP = 1e-4;
const CONVERGED_GAIN = 1e-4;
/** The relative cost decrease is measured against at least this cost (a graph at zero cost has converged). */
const COST_FLOOR = 1e-12;
/** Information added to a fixed node's diagonal: it pins the gauge without a separate constraint. */
const GAUGE_INFO = 1e12;

function wrap(a: number): number {
  return a - 2 * Math.PI * Math.floor((a + Math.PI) / (2 * Math.PI));
}

export class PoseGraph {
  readonly poses: Pose2[] = [];
  readonly edges: PoseEdge[] = [];
  /** Nodes held fixed at their value (gauge). */
  readonly fixed = new Set<number>();

  addNode(p: Pose2): number {
    this.poses.push({ ...p });
    return this.poses.length - 1;
  }

  addEdge(e: Omit<PoseEdge, 'enabled'> & { enabled?: boolean }): PoseEdge {
    const edge: PoseEdge = { enabled: true, ...e };
    this.edges.push(edge);
    return edge;
  }

  /** Error of one edge: t2v(Z⁻¹ · (X_i⁻¹ X_j)) as (ex, ey, eθ). */
  edgeError(e: PoseEdge, out = new Float64Array(3)): Float64Array {
    const a = this.poses[e.from]!;
    const b = this.poses[e.to]!;
    const ca = Math.cos(a.theta);
    const sa = Math.sin(a.theta);
    const dx = b.x - a.x;
    const dy = b.y - a.y;
    // Relative pose of b in a.
    const rx = ca * dx + sa * dy;
    const ry = -sa * dx + ca * dy;
    const cz = Math.cos(e.z.theta);
    const sz = Math.sin(e.z.theta);
    const ex = rx - e.z.x;
    const ey = ry - e.z.y;
    out[0] = cz * ex + sz * ey;
    out[1] = -sz * ex + cz * ey;
    out[2] = wrap(b.theta - a.theta - e.z.theta);
    return out;
  }

  /** Robust cost of one edge and its IRLS weight. */
  private robust(e: PoseEdge, err: Float64Array): { cost: number; weight: number } {
    const chi2 = e.info ? quadratic(e.info, err) : e.infoXY * (err[0]! * err[0]! + err[1]! * err[1]!) + e.infoTheta * err[2]! * err[2]!;
    if (e.huber > 0) {
      const r = Math.sqrt(chi2);
      if (r > e.huber) return { cost: 2 * e.huber * r - e.huber * e.huber, weight: e.huber / r };
    }
    return { cost: chi2, weight: 1 };
  }

  cost(): number {
    const err = new Float64Array(3);
    let c = 0;
    for (const e of this.edges) {
      if (!e.enabled) continue;
      this.edgeError(e, err);
      c += this.robust(e, err).cost;
    }
    return c;
  }

  /** Levenberg–Marquardt; returns how it went. Nodes in `fixed` (and node 0 if none) do not move. */
  optimize(maxIterations = 10): OptimizeResult {
    const n = this.poses.length;
    const initialCost = this.cost();
    if (n < 2) return { iterations: 0, initialCost, finalCost: initialCost };
    if (this.fixed.size === 0) this.fixed.add(0);
    let lambda = LM_INITIAL_LAMBDA;
    let current = initialCost;
    let it = 0;
    // The acting edges and the sparsity pattern stay put over the iterations: ordered and laid out once.
    const pattern = new EdgePattern(n, this.edges);
    const chol = new BlockCholesky(n, pattern.keys);
    for (; it < maxIterations; it++) {
      const sys = this.linearize(pattern);
      this.gaugeAndDamp(sys.diag, lambda);
      const saved = this.poses.map((p) => ({ ...p }));
      const dx = chol.solve(sys.diag, sys.off, sys.rhs);
      if (!dx) {
        lambda *= LM_LAMBDA_FACTOR;
        continue;
      }
      const maxStep = this.applyStep(dx);
      const next = this.cost();
      if (next <= current) {
        const gain = (current - next) / Math.max(COST_FLOOR, current);
        current = next;
        lambda = Math.max(LM_MIN_LAMBDA, lambda / LM_LAMBDA_FACTOR);
        if (maxStep < CONVERGED_STEP || gain < CONVERGED_GAIN) {
          it++;
          break;
        }
      } else {
        for (let i = 0; i < n; i++) Object.assign(this.poses[i]!, saved[i]!);
        lambda *= LM_LAMBDA_FACTOR;
        if (lambda > LM_MAX_LAMBDA) break;
      }
    }
    return { iterations: it, initialCost, finalCost: current };
  }

  /** The Gauss-Newton system JᵀΩJ Δ = −JᵀΩe of all acting edges at the current poses (IRLS weights). */
  private linearize(pattern: EdgePattern): { diag: Float64Array; off: Float64Array; rhs: Float64Array } {
    const n = this.poses.length;
    const diag = new Float64Array(9 * n);
    const off = new Float64Array(9 * pattern.keys.length);
    const rhs = new Float64Array(3 * n);
    const err = new Float64Array(3);
    const A = new Float64Array(9);
    const B = new Float64Array(9);
    const blk = new Float64Array(9);
    const om = new Float64Array(9);
    for (let q = 0; q < pattern.edges.length; q++) {
      const e = pattern.edges[q]!;
      const a = this.poses[e.from]!;
      const b = this.poses[e.to]!;
      this.edgeError(e, err);
      const { weight } = this.robust(e, err);
      edgeJacobians(a, b, e.z, A, B);
      // Ω (weighted): the edge's full information, or its diagonal.
      if (e.info) for (let k = 0; k < 9; k++) om[k] = e.info[k]! * weight;
      else {
        om.fill(0);
        om[0] = om[4] = e.infoXY * weight;
        om[8] = e.infoTheta * weight;
      }
      // Hessian blocks JᵀΩJ and gradient JᵀΩe.
      const full = e.info !== undefined;
      jtOmegaJ(A, om, A, full, blk);
      for (let k = 0; k < 9; k++) diag[9 * e.from + k]! += blk[k]!;
      jtOmegaJ(B, om, B, full, blk);
      for (let k = 0; k < 9; k++) diag[9 * e.to + k]! += blk[k]!;
      jtOmegaJ(A, om, B, full, blk);
      const t = pattern.slot[q]!;
      // H[from][to], kept as the lower block H[max][min] (transposed when from < to).
      if (t < 0) for (let k = 0; k < 9; k++) diag[9 * e.from + k]! += blk[k]!;
      else if (e.from > e.to) for (let k = 0; k < 9; k++) off[9 * t + k]! += blk[k]!;
      else for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) off[9 * t + 3 * r + c]! += blk[3 * c + r]!;
      addGradient(rhs, e.from, A, om, err);
      addGradient(rhs, e.to, B, om, err);
    }
    return { diag, off, rhs };
  }

  /** Pins the fixed nodes (gauge) and adds the Levenberg–Marquardt damping λ(1 + diag). */
  private gaugeAndDamp(d: Float64Array, lambda: number): void {
    for (let i = 0; i < this.poses.length; i++) {
      if (this.fixed.has(i)) {
        d[9 * i]! += GAUGE_INFO;
        d[9 * i + 4]! += GAUGE_INFO;
        d[9 * i + 8]! += GAUGE_INFO;
      }
      for (const k of [0, 4, 8]) d[9 * i + k]! += lambda * (1 + d[9 * i + k]!);
    }
  }

  /** Adds the step to every pose; returns its largest component. */
  private applyStep(dx: Float64Array): number {
    let maxStep = 0;
    for (let i = 0; i < this.poses.length; i++) {
      const p = this.poses[i]!;
      p.x += dx[3 * i]!;
      p.y += dx[3 * i + 1]!;
      p.theta = wrap(p.theta + dx[3 * i + 2]!);
      maxStep = Math.max(maxStep, Math.abs(dx[3 * i]!), Math.abs(dx[3 * i + 1]!), Math.abs(dx[3 * i + 2]!));
    }
    return maxStep;
  }
}

/**
 * The acting edges of one optimisation, and where each edge's off-diagonal block goes: slot[q]
 * indexes keys (H[i][j], i > j, as i·n + j, in the order the edges first reach them), or −1 for an
 * edge from a node to itself.
 */
class EdgePattern {
  readonly edges: PoseEdge[];
  readonly slot: Int32Array;
  readonly keys: number[] = [];

  constructor(n: number, all: readonly PoseEdge[]) {
    this.edges = all.filter((e) => e.enabled);
    this.slot = new Int32Array(this.edges.length);
    const index = new Map<number, number>();
    this.edges.forEach((e, q) => {
      if (e.from === e.to) {
        this.slot[q] = -1;
        return;
      }
      const key = Math.max(e.from, e.to) * n + Math.min(e.from, e.to);
      let t = index.get(key);
      if (t === undefined) {
        t = this.keys.length;
        index.set(key, t);
        this.keys.push(key);
      }
      this.slot[q] = t;
    });
  }
}

/** out = Pᵀ Ω Q (3×3, row-major), Ω full or (when !full) diagonal. */
function jtOmegaJ(P: Float64Array, om: Float64Array, Q: Float64Array, full: boolean, out: Float64Array): void {
  for (let r = 0; r < 3; r++)
    for (let c = 0; c < 3; c++) {
      let s = 0;
      if (full) for (let k = 0; k < 3; k++) for (let l = 0; l < 3; l++) s += P[3 * k + r]! * om[3 * k + l]! * Q[3 * l + c]!;
      else for (let k = 0; k < 3; k++) s += P[3 * k + r]! * om[4 * k]! * Q[3 * k + c]!;
      out[3 * r + c] = s;
    }
}

/** rhs[node] −= Jᵀ Ω e. */
function addGradient(rhs: Float64Array, node: number, J: Float64Array, om: Float64Array, err: Float64Array): void {
  let g0 = 0, g1 = 0, g2 = 0;
  for (let k = 0; k < 3; k++) {
    const we = om[3 * k]! * err[0]! + om[3 * k + 1]! * err[1]! + om[3 * k + 2]! * err[2]!;
    g0 += J[3 * k]! * we;
    g1 += J[3 * k + 1]! * we;
    g2 += J[3 * k + 2]! * we;
  }
  rhs[3 * node]! += -g0;
  rhs[3 * node + 1]! += -g1;
  rhs[3 * node + 2]! += -g2;
}

/** eᵀ Ω e for a row-major 3×3 Ω. */
function quadratic(om: Float64Array, e: Float64Array): number {
  let s = 0;
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) s += e[r]! * om[3 * r + c]! * e[c]!;
  return s;
}

/** A = ∂e/∂x_a, B = ∂e/∂x_b (row-major 3×3) of the error of measurement z between poses a and b. */
function edgeJacobians(a: Pose2, b: Pose2, z: Pose2, A: Float64Array, B: Float64Array): void {
  const ca = Math.cos(a.theta);
  const sa = Math.sin(a.theta);
  const cz = Math.cos(z.theta);
  const sz = Math.sin(z.theta);
  // M = R_zᵀ R_aᵀ (2×2), and dR_aᵀ/dθ_a · (t_b − t_a).
  const m00 = cz * ca - sz * sa; // (R_z^T R_a^T) = R(−θz−θa)
  const m01 = cz * sa + sz * ca;
  const m10 = -m01;
  const m11 = m00;
  const dx = b.x - a.x;
  const dy = b.y - a.y;
  const gx = -sa * dx + ca * dy; // d(rx)/dθa
  const gy = -ca * dx - sa * dy; // d(ry)/dθa
  const jt0 = cz * gx + sz * gy;
  const jt1 = -sz * gx + cz * gy;
  A[0] = -m00; A[1] = -m01; A[2] = jt0;
  A[3] = -m10; A[4] = -m11; A[5] = jt1;
  A[6] = 0; A[7] = 0; A[8] = -1;
  B[0] = m00; B[1] = m01; B[2] = 0;
  B[3] = m10; B[4] = m11; B[5] = 0;
  B[6] = 0; B[7] = 0; B[8] = 1;
}
