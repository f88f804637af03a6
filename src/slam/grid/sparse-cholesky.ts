/**
 * Sparse Cholesky factorisation of a symmetric positive definite matrix made of 3×3 blocks
 * (one block row per pose), with a minimum-degree elimination order (George & Liu 1989) so
 * the fill stays small on SLAM graphs: a chain with loop closures factors in near-linear time.
 * Pure TypeScript on typed arrays; no native dependency.
 */
import { MinHeap } from '../../core/heap.js';

/** Minimum-degree elimination order of the block graph. Returns order[k] = node eliminated k-th. */
export function minimumDegreeOrder(n: number, edges: Iterable<[number, number]>): Int32Array {
  const adj: Set<number>[] = [];
  for (let i = 0; i < n; i++) adj.push(new Set());
  for (const [a, b] of edges) {
    if (a === b) continue;
    adj[a]!.add(b);
    adj[b]!.add(a);
  }
  // Min-heap on (degree, node), lexicographic, as the single key degree·n + node (exact: < n²).
  // Lazy deletion: a node is pushed again whenever its degree changes; stale copies are skipped.
  const heap = new MinHeap(n);
  const push = (d: number, v: number): void => heap.push(v, d * n + v);
  for (let i = 0; i < n; i++) push(adj[i]!.size, i);
  const done = new Uint8Array(n);
  const order = new Int32Array(n);
  let k = 0;
  while (k < n) {
    const key = heap.topKey();
    const v = heap.pop();
    const d = (key - v) / n;
    if (done[v] || d !== adj[v]!.size) continue;
    done[v] = 1;
    order[k++] = v;
    const nb = [...adj[v]!];
    for (const a of nb) adj[a]!.delete(v);
    for (let i = 0; i < nb.length; i++) {
      const a = nb[i]!;
      for (let j = i + 1; j < nb.length; j++) {
        const b = nb[j]!;
        adj[a]!.add(b);
        adj[b]!.add(a);
      }
    }
    for (const a of nb) push(adj[a]!.size, a);
    adj[v]!.clear();
  }
  return order;
}

/**
 * The elimination order and the factor's block pattern of one sparsity pattern, found once and
 * reused for every system of that pattern (each Levenberg–Marquardt iteration of one optimisation
 * solves the same pattern). The numbers come out as eliminating block by block in maps would:
 * the same operations in the same order.
 */
export class BlockCholesky {
  readonly n: number;
  /** Elimination position of each node. */
  private readonly pos: Int32Array;
  /** The factor's block slot of each system block (keys[t]), and whether it is that block transposed. */
  private readonly slotOfKey: Int32Array;
  private readonly transposed: Uint8Array;
  private readonly slots: number;
  /** Per column c (elimination position): its rows r > c, ascending, and the slot of each L[r][c]. */
  private readonly rowsOf: Int32Array[] = [];
  private readonly slotsOf: Int32Array[] = [];
  /** Per column, for each pair of its rows y < x: the slot of the block L[rows[x]][rows[y]] they update. */
  private readonly pairSlots: Int32Array[] = [];

  /** keys: the off-diagonal system blocks H[i][j] (i > j) as i·n + j, in the order their values come. */
  constructor(n: number, keys: readonly number[]) {
    this.n = n;
    const order = minimumDegreeOrder(n, keys.map((key): [number, number] => [Math.floor(key / n), key % n]));
    const pos = new Int32Array(n);
    for (let k = 0; k < n; k++) pos[order[k]!] = k;
    this.pos = pos;
    // Slots of the factor's blocks L[r][c] (r > c, elimination positions), keyed r·n + c.
    const slot = new Map<number, number>();
    const colRows: Set<number>[] = Array.from({ length: n }, () => new Set<number>());
    this.slotOfKey = new Int32Array(keys.length);
    this.transposed = new Uint8Array(keys.length);
    keys.forEach((key, t) => {
      let r = pos[Math.floor(key / n)]!;
      let c = pos[key % n]!;
      if (r < c) {
        [r, c] = [c, r];
        this.transposed[t] = 1;
      }
      this.slotOfKey[t] = slot.size;
      slot.set(r * n + c, slot.size);
      colRows[c]!.add(r);
    });
    // The fill: eliminating column c joins every pair of its rows.
    for (let c = 0; c < n; c++) {
      const rows = Int32Array.from(colRows[c]!).sort();
      this.rowsOf.push(rows);
      this.slotsOf.push(rows.map((r) => slot.get(r * n + c)!));
      const pairs = new Int32Array((rows.length * (rows.length - 1)) / 2);
      let q = 0;
      for (let x = 0; x < rows.length; x++) {
        for (let y = 0; y < x; y++) {
          const key = rows[x]! * n + rows[y]!;
          let sl = slot.get(key);
          if (sl === undefined) {
            sl = slot.size;
            slot.set(key, sl);
            colRows[rows[y]!]!.add(rows[x]!);
          }
          pairs[q++] = sl;
        }
      }
      this.pairSlots.push(pairs);
    }
    this.slots = slot.size;
  }

  /**
   * Solves H x = rhs, H given by its diagonal blocks (9 per node) and its off-diagonal blocks in
   * the order of the constructor's keys (9 each, row-major). Null when H is not positive definite.
   */
  solve(diag: Float64Array, off: Float64Array, rhs: Float64Array): Float64Array | null {
    const { n, pos } = this;
    const F = new Float64Array(9 * this.slots);
    for (let t = 0; t < this.slotOfKey.length; t++) {
      const o = 9 * this.slotOfKey[t]!;
      if (!this.transposed[t]) for (let k = 0; k < 9; k++) F[o + k] = off[9 * t + k]!;
      else for (let p = 0; p < 3; p++) for (let q = 0; q < 3; q++) F[o + 3 * p + q] = off[9 * t + 3 * q + p]!;
    }
    const D = new Float64Array(9 * n);
    for (let i = 0; i < n; i++) D.set(diag.subarray(9 * i, 9 * i + 9), 9 * pos[i]!);
    const Lcc = this.factorize(F, D);
    if (!Lcc) return null;
    const y = new Float64Array(3 * n);
    for (let i = 0; i < n; i++) y.set(rhs.subarray(3 * i, 3 * i + 3), 3 * pos[i]!);
    this.forwardSubstitute(F, Lcc, y);
    this.backSubstitute(F, Lcc, y);
    const out = new Float64Array(3 * n);
    for (let i = 0; i < n; i++) out.set(y.subarray(3 * pos[i]!, 3 * pos[i]! + 3), 3 * i);
    return out;
  }

  /** Block Cholesky in place: F's blocks become L[r][c], D is consumed; returns the pivots' factors. */
  private factorize(F: Float64Array, D: Float64Array): Float64Array | null {
    const Lcc = new Float64Array(9 * this.n);
    const tmp = new Float64Array(9);
    for (let c = 0; c < this.n; c++) {
      if (!chol3(D, 9 * c, Lcc, 9 * c)) return null;
      const rows = this.rowsOf[c]!, sl = this.slotsOf[c]!, pairs = this.pairSlots[c]!;
      // L[r][c] = A[r][c] · L_cc^{-T}
      for (let x = 0; x < rows.length; x++) rightSolveLT(F, 9 * sl[x]!, Lcc, 9 * c);
      let q = 0;
      for (let x = 0; x < rows.length; x++) {
        const r = rows[x]!;
        const lr = 9 * sl[x]!;
        // Diagonal update D_r -= L_r L_rᵀ
        mulABt(F, lr, F, lr, tmp);
        for (let k = 0; k < 9; k++) D[9 * r + k]! -= tmp[k]!;
        for (let y = 0; y < x; y++) {
          // r > s: A[r][s] -= L_r L_sᵀ
          const o = 9 * pairs[q++]!;
          mulABt(F, lr, F, 9 * sl[y]!, tmp);
          for (let k = 0; k < 9; k++) F[o + k]! -= tmp[k]!;
        }
      }
    }
    return Lcc;
  }

  /** L y = b in place (b in elimination positions). */
  private forwardSubstitute(F: Float64Array, Lcc: Float64Array, y: Float64Array): void {
    for (let c = 0; c < this.n; c++) {
      const l = 9 * c;
      const y0 = y[3 * c]! / Lcc[l]!;
      const y1 = (y[3 * c + 1]! - Lcc[l + 3]! * y0) / Lcc[l + 4]!;
      const y2 = (y[3 * c + 2]! - Lcc[l + 6]! * y0 - Lcc[l + 7]! * y1) / Lcc[l + 8]!;
      y[3 * c] = y0;
      y[3 * c + 1] = y1;
      y[3 * c + 2] = y2;
      const rows = this.rowsOf[c]!, sl = this.slotsOf[c]!;
      for (let x = 0; x < rows.length; x++) {
        const r = rows[x]!, b = 9 * sl[x]!;
        y[3 * r]! -= F[b]! * y0 + F[b + 1]! * y1 + F[b + 2]! * y2;
        y[3 * r + 1]! -= F[b + 3]! * y0 + F[b + 4]! * y1 + F[b + 5]! * y2;
        y[3 * r + 2]! -= F[b + 6]! * y0 + F[b + 7]! * y1 + F[b + 8]! * y2;
      }
    }
  }

  /** Lᵀ x = y in place. */
  private backSubstitute(F: Float64Array, Lcc: Float64Array, y: Float64Array): void {
    for (let c = this.n - 1; c >= 0; c--) {
      let v0 = y[3 * c]!;
      let v1 = y[3 * c + 1]!;
      let v2 = y[3 * c + 2]!;
      const rows = this.rowsOf[c]!, sl = this.slotsOf[c]!;
      for (let x = 0; x < rows.length; x++) {
        const r = rows[x]!, b = 9 * sl[x]!;
        const x0 = y[3 * r]!;
        const x1 = y[3 * r + 1]!;
        const x2 = y[3 * r + 2]!;
        v0 -= F[b]! * x0 + F[b + 3]! * x1 + F[b + 6]! * x2;
        v1 -= F[b + 1]! * x0 + F[b + 4]! * x1 + F[b + 7]! * x2;
        v2 -= F[b + 2]! * x0 + F[b + 5]! * x1 + F[b + 8]! * x2;
      }
      const l = 9 * c;
      const x2 = v2 / Lcc[l + 8]!;
      const x1 = (v1 - Lcc[l + 7]! * x2) / Lcc[l + 4]!;
      const x0 = (v0 - Lcc[l + 3]! * x1 - Lcc[l + 6]! * x2) / Lcc[l]!;
      y[3 * c] = x0;
      y[3 * c + 1] = x1;
      y[3 * c + 2] = x2;
    }
  }
}

/** Lower Cholesky factor of the symmetric 3×3 block a[i..i+9) into L[j..j+9); false if not positive definite. */
function chol3(a: Float64Array, i: number, L: Float64Array, j: number): boolean {
  const l00 = a[i]!;
  if (!(l00 > 0)) return false;
  const L00 = Math.sqrt(l00);
  const L10 = a[i + 3]! / L00;
  const L20 = a[i + 6]! / L00;
  const d1 = a[i + 4]! - L10 * L10;
  if (!(d1 > 0)) return false;
  const L11 = Math.sqrt(d1);
  const L21 = (a[i + 7]! - L20 * L10) / L11;
  const d2 = a[i + 8]! - L20 * L20 - L21 * L21;
  if (!(d2 > 0)) return false;
  L[j] = L00;
  L[j + 3] = L10;
  L[j + 4] = L11;
  L[j + 6] = L20;
  L[j + 7] = L21;
  L[j + 8] = Math.sqrt(d2);
  return true;
}

/** B ← B · L^{-T} for lower-triangular L (row by row: solve L xᵀ = bᵀ); B at B[b..b+9), L at L[l..l+9). */
function rightSolveLT(B: Float64Array, b: number, L: Float64Array, l: number): void {
  for (let r = 0; r < 3; r++) {
    const b0 = B[b + 3 * r]!;
    const b1 = B[b + 3 * r + 1]!;
    const b2 = B[b + 3 * r + 2]!;
    const x0 = b0 / L[l]!;
    const x1 = (b1 - L[l + 3]! * x0) / L[l + 4]!;
    const x2 = (b2 - L[l + 6]! * x0 - L[l + 7]! * x1) / L[l + 8]!;
    B[b + 3 * r] = x0;
    B[b + 3 * r + 1] = x1;
    B[b + 3 * r + 2] = x2;
  }
}

/** out = A · Bᵀ (3×3 blocks at A[a..], B[b..]). */
function mulABt(A: Float64Array, a: number, B: Float64Array, b: number, out: Float64Array): void {
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 3; j++) {
      out[3 * i + j] = A[a + 3 * i]! * B[b + 3 * j]! + A[a + 3 * i + 1]! * B[b + 3 * j + 1]! + A[a + 3 * i + 2]! * B[b + 3 * j + 2]!;
    }
  }
}
