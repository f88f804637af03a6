/**
 * SE(2) pose-graph optimisation (Grisetti et al. 2010, "A tutorial on graph-based SLAM"):
 * Levenberg–Marquardt over all node poses, each edge a relative pose measurement with a
 * diagonal information matrix, loop edges under a Huber kernel so one bad closure cannot
 * drag the whole map. The linear systems are solved by the block sparse Cholesky.
 */
import type { Pose2 } from '../../core/pose.js';
import { BlockSparseSystem, solveBlockSparse } from './sparse-cholesky.js';

export interface PoseEdge {
  from: number;
  to: number;
  /** Measured pose of `to` in the frame of `from`. */
  z: Pose2;
  /** Diagonal information (1/σ²) for x, y [1/m²] and θ [1/rad²]. */
  infoXY: number;
  infoTheta: number;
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
    const chi2 = e.infoXY * (err[0]! * err[0]! + err[1]! * err[1]!) + e.infoTheta * err[2]! * err[2]!;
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
    let lambda = 1e-4;
    let current = initialCost;
    let it = 0;
    const err = new Float64Array(3);
    const A = new Float64Array(9);
    const B = new Float64Array(9);
    const blk = new Float64Array(9);
    for (; it < maxIterations; it++) {
      const sys = new BlockSparseSystem(n);
      for (const e of this.edges) {
        if (!e.enabled) continue;
        const a = this.poses[e.from]!;
        const b = this.poses[e.to]!;
        this.edgeError(e, err);
        const { weight } = this.robust(e, err);
        const ca = Math.cos(a.theta);
        const sa = Math.sin(a.theta);
        const cz = Math.cos(e.z.theta);
        const sz = Math.sin(e.z.theta);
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
        // A = ∂e/∂x_a, B = ∂e/∂x_b (row-major 3×3).
        A[0] = -m00; A[1] = -m01; A[2] = jt0;
        A[3] = -m10; A[4] = -m11; A[5] = jt1;
        A[6] = 0; A[7] = 0; A[8] = -1;
        B[0] = m00; B[1] = m01; B[2] = 0;
        B[3] = m10; B[4] = m11; B[5] = 0;
        B[6] = 0; B[7] = 0; B[8] = 1;
        const w0 = e.infoXY * weight;
        const w2 = e.infoTheta * weight;
        const om = [w0, w0, w2];
        // Hessian blocks JᵀΩJ and gradient JᵀΩe.
        const addJtJ = (P: Float64Array, Q: Float64Array): void => {
          for (let r = 0; r < 3; r++)
            for (let c = 0; c < 3; c++) {
              let s = 0;
              for (let k = 0; k < 3; k++) s += P[3 * k + r]! * om[k]! * Q[3 * k + c]!;
              blk[3 * r + c] = s;
            }
        };
        addJtJ(A, A);
        sys.addBlock(e.from, e.from, blk);
        addJtJ(B, B);
        sys.addBlock(e.to, e.to, blk);
        addJtJ(A, B);
        sys.addBlock(e.from, e.to, blk);
        for (const [node, J] of [[e.from, A], [e.to, B]] as const) {
          let g0 = 0, g1 = 0, g2 = 0;
          for (let k = 0; k < 3; k++) {
            const we = om[k]! * err[k]!;
            g0 += J[3 * k]! * we;
            g1 += J[3 * k + 1]! * we;
            g2 += J[3 * k + 2]! * we;
          }
          sys.addRhs(node, -g0, -g1, -g2);
        }
      }
      // Gauge and damping.
      for (let i = 0; i < n; i++) {
        const d = sys.diag;
        if (this.fixed.has(i)) {
          d[9 * i]! += 1e12;
          d[9 * i + 4]! += 1e12;
          d[9 * i + 8]! += 1e12;
        }
        for (const k of [0, 4, 8]) d[9 * i + k]! += lambda * (1 + d[9 * i + k]!);
      }
      const saved = this.poses.map((p) => ({ ...p }));
      const dx = solveBlockSparse(sys);
      if (!dx) {
        lambda *= 10;
        continue;
      }
      let maxStep = 0;
      for (let i = 0; i < n; i++) {
        const p = this.poses[i]!;
        p.x += dx[3 * i]!;
        p.y += dx[3 * i + 1]!;
        p.theta = wrap(p.theta + dx[3 * i + 2]!);
        maxStep = Math.max(maxStep, Math.abs(dx[3 * i]!), Math.abs(dx[3 * i + 1]!), Math.abs(dx[3 * i + 2]!));
      }
      const next = this.cost();
      if (next <= current) {
        const gain = (current - next) / Math.max(1e-12, current);
        current = next;
        lambda = Math.max(1e-9, lambda / 10);
        // Converged: steps below 0.1 mm / 0.01° or the cost no longer moves.
        if (maxStep < 1e-4 || gain < 1e-4) {
          it++;
          break;
        }
      } else {
        for (let i = 0; i < n; i++) Object.assign(this.poses[i]!, saved[i]!);
        lambda *= 10;
        if (lambda > 1e6) break;
      }
    }
    return { iterations: it, initialCost, finalCost: current };
  }
}
