/**
 * Sparse Cholesky factorisation of a symmetric positive definite matrix made of 3×3 blocks
 * (one block row per pose), with a minimum-degree elimination order (George & Liu 1989) so
 * the fill stays small on SLAM graphs: a chain with loop closures factors in near-linear time.
 * Pure TypeScript on typed arrays; no native dependency.
 */
import { MinHeap } from '../../core/heap.js';

export class BlockSparseSystem {
  readonly n: number;
  /** Diagonal blocks, 9 per node (row-major). */
  readonly diag: Float64Array;
  /** Off-diagonal blocks H[i][j] for i > j, keyed i·n + j. */
  readonly off = new Map<number, Float64Array>();
  readonly rhs: Float64Array;

  constructor(n: number) {
    this.n = n;
    this.diag = new Float64Array(9 * n);
    this.rhs = new Float64Array(3 * n);
  }

  /** Adds the 3×3 block `b` (row-major) to H[i][j] (and, implicitly, its transpose to H[j][i]). */
  addBlock(i: number, j: number, b: ArrayLike<number>): void {
    if (i === j) {
      for (let k = 0; k < 9; k++) this.diag[9 * i + k]! += b[k]!;
      return;
    }
    let r = i;
    let c = j;
    let transpose = false;
    if (i < j) {
      r = j;
      c = i;
      transpose = true;
    }
    const key = r * this.n + c;
    let blk = this.off.get(key);
    if (!blk) {
      blk = new Float64Array(9);
      this.off.set(key, blk);
    }
    if (!transpose) for (let k = 0; k < 9; k++) blk[k]! += b[k]!;
    else for (let p = 0; p < 3; p++) for (let q = 0; q < 3; q++) blk[3 * p + q]! += b[3 * q + p]!;
  }

  addRhs(i: number, v0: number, v1: number, v2: number): void {
    this.rhs[3 * i]! += v0;
    this.rhs[3 * i + 1]! += v1;
    this.rhs[3 * i + 2]! += v2;
  }
}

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
 * Solves H x = rhs for the block system. Returns null when H is not positive definite.
 * The system is consumed (its blocks are overwritten by the factor).
 */
export function solveBlockSparse(sys: BlockSparseSystem): Float64Array | null {
  const n = sys.n;
  const edges: [number, number][] = [];
  for (const key of sys.off.keys()) edges.push([Math.floor(key / n), key % n]);
  const order = minimumDegreeOrder(n, edges);
  const pos = new Int32Array(n);
  for (let k = 0; k < n; k++) pos[order[k]!] = k;
  const f = factorize(sys, pos);
  if (!f) return null;
  const y = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) y.set(sys.rhs.subarray(3 * i, 3 * i + 3), 3 * pos[i]!);
  forwardSubstitute(f, y);
  backSubstitute(f, y);
  const out = new Float64Array(3 * n);
  for (let i = 0; i < n; i++) out.set(y.subarray(3 * pos[i]!, 3 * pos[i]! + 3), 3 * i);
  return out;
}

/** The block Cholesky factor L, in elimination positions. */
interface Factor {
  n: number;
  /** Off-diagonal blocks L[r][c] (r > c), keyed r·n + c. */
  A: Map<number, Float64Array>;
  /** Lower Cholesky factor of each pivot block, 9 per position. */
  Lcc: Float64Array;
  /** Rows r > c with a block L[r][c], per column c. */
  rowsOf: Int32Array[];
}

/** Block Cholesky of the system permuted to elimination positions `pos`; null if not positive definite. */
function factorize(sys: BlockSparseSystem, pos: Int32Array): Factor | null {
  const n = sys.n;
  // Working blocks in elimination positions: A[r][c] for r > c keyed r·n + c, plus per-column row sets.
  const A = new Map<number, Float64Array>();
  const colRows: Set<number>[] = [];
  for (let k = 0; k < n; k++) colRows.push(new Set());
  for (const [key, blk] of sys.off) {
    const i = Math.floor(key / n);
    const j = key % n;
    let r = pos[i]!;
    let c = pos[j]!;
    let b = blk;
    if (r < c) {
      [r, c] = [c, r];
      b = transpose3(blk);
    }
    A.set(r * n + c, b);
    colRows[c]!.add(r);
  }
  const D = new Float64Array(9 * n);
  for (let i = 0; i < n; i++) D.set(sys.diag.subarray(9 * i, 9 * i + 9), 9 * pos[i]!);

  const Lcc = new Float64Array(9 * n);
  const rowsOf: Int32Array[] = new Array<Int32Array>(n);
  const tmp = new Float64Array(9);
  for (let c = 0; c < n; c++) {
    const L = chol3(D.subarray(9 * c, 9 * c + 9));
    if (!L) return null;
    Lcc.set(L, 9 * c);
    const rows = Int32Array.from(colRows[c]!).sort();
    rowsOf[c] = rows;
    // L[r][c] = A[r][c] · L_cc^{-T}
    for (const r of rows) {
      const blk = A.get(r * n + c)!;
      rightSolveLT(blk, L);
    }
    for (let x = 0; x < rows.length; x++) {
      const r = rows[x]!;
      const Lr = A.get(r * n + c)!;
      // Diagonal update D_r -= L_r L_rᵀ
      mulABt(Lr, Lr, tmp);
      for (let k = 0; k < 9; k++) D[9 * r + k]! -= tmp[k]!;
      for (let y = 0; y < x; y++) {
        const s = rows[y]!;
        const Ls = A.get(s * n + c)!;
        // r > s: A[r][s] -= L_r L_sᵀ
        const key = r * n + s;
        let blk = A.get(key);
        if (!blk) {
          blk = new Float64Array(9);
          A.set(key, blk);
          colRows[s]!.add(r);
        }
        mulABt(Lr, Ls, tmp);
        for (let k = 0; k < 9; k++) blk[k]! -= tmp[k]!;
      }
    }
  }
  return { n, A, Lcc, rowsOf };
}

/** L y = b in place (b in elimination positions). */
function forwardSubstitute({ n, A, Lcc, rowsOf }: Factor, y: Float64Array): void {
  for (let c = 0; c < n; c++) {
    const L = Lcc.subarray(9 * c, 9 * c + 9);
    const b0 = y[3 * c]!;
    const y0 = b0 / L[0]!;
    const y1 = (y[3 * c + 1]! - L[3]! * y0) / L[4]!;
    const y2 = (y[3 * c + 2]! - L[6]! * y0 - L[7]! * y1) / L[8]!;
    y[3 * c] = y0;
    y[3 * c + 1] = y1;
    y[3 * c + 2] = y2;
    for (const r of rowsOf[c]!) {
      const B = A.get(r * n + c)!;
      y[3 * r]! -= B[0]! * y0 + B[1]! * y1 + B[2]! * y2;
      y[3 * r + 1]! -= B[3]! * y0 + B[4]! * y1 + B[5]! * y2;
      y[3 * r + 2]! -= B[6]! * y0 + B[7]! * y1 + B[8]! * y2;
    }
  }
}

/** Lᵀ x = y in place. */
function backSubstitute({ n, A, Lcc, rowsOf }: Factor, y: Float64Array): void {
  for (let c = n - 1; c >= 0; c--) {
    let v0 = y[3 * c]!;
    let v1 = y[3 * c + 1]!;
    let v2 = y[3 * c + 2]!;
    for (const r of rowsOf[c]!) {
      const B = A.get(r * n + c)!;
      const x0 = y[3 * r]!;
      const x1 = y[3 * r + 1]!;
      const x2 = y[3 * r + 2]!;
      v0 -= B[0]! * x0 + B[3]! * x1 + B[6]! * x2;
      v1 -= B[1]! * x0 + B[4]! * x1 + B[7]! * x2;
      v2 -= B[2]! * x0 + B[5]! * x1 + B[8]! * x2;
    }
    const L = Lcc.subarray(9 * c, 9 * c + 9);
    const x2 = v2 / L[8]!;
    const x1 = (v1 - L[7]! * x2) / L[4]!;
    const x0 = (v0 - L[3]! * x1 - L[6]! * x2) / L[0]!;
    y[3 * c] = x0;
    y[3 * c + 1] = x1;
    y[3 * c + 2] = x2;
  }
}

function transpose3(b: Float64Array): Float64Array {
  return Float64Array.of(b[0]!, b[3]!, b[6]!, b[1]!, b[4]!, b[7]!, b[2]!, b[5]!, b[8]!);
}

/** Lower Cholesky factor of a symmetric 3×3 block; null if not positive definite. */
function chol3(a: Float64Array): Float64Array | null {
  const l00 = a[0]!;
  if (!(l00 > 0)) return null;
  const L00 = Math.sqrt(l00);
  const L10 = a[3]! / L00;
  const L20 = a[6]! / L00;
  const d1 = a[4]! - L10 * L10;
  if (!(d1 > 0)) return null;
  const L11 = Math.sqrt(d1);
  const L21 = (a[7]! - L20 * L10) / L11;
  const d2 = a[8]! - L20 * L20 - L21 * L21;
  if (!(d2 > 0)) return null;
  const L22 = Math.sqrt(d2);
  return Float64Array.of(L00, 0, 0, L10, L11, 0, L20, L21, L22);
}

/** B ← B · L^{-T} for lower-triangular L (row by row: solve L xᵀ = bᵀ). */
function rightSolveLT(B: Float64Array, L: Float64Array): void {
  for (let r = 0; r < 3; r++) {
    const b0 = B[3 * r]!;
    const b1 = B[3 * r + 1]!;
    const b2 = B[3 * r + 2]!;
    const x0 = b0 / L[0]!;
    const x1 = (b1 - L[3]! * x0) / L[4]!;
    const x2 = (b2 - L[6]! * x0 - L[7]! * x1) / L[8]!;
    B[3 * r] = x0;
    B[3 * r + 1] = x1;
    B[3 * r + 2] = x2;
  }
}

/** out = A · Bᵀ (3×3). */
function mulABt(A: Float64Array, B: Float64Array, out: Float64Array): void {
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 3; j++) {
      out[3 * i + j] = A[3 * i]! * B[3 * j]! + A[3 * i + 1]! * B[3 * j + 1]! + A[3 * i + 2]! * B[3 * j + 2]!;
    }
  }
}
