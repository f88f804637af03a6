/**
 * A submap: a small probability grid built from a run of consecutive scans in the local
 * (scan-matching) frame, rigid once finished (Hess et al. 2016, "Real-time loop closure in
 * 2D LIDAR SLAM", the Cartographer design). The pose graph moves whole submaps; their
 * insides never change after they are finished, so the global map is the submaps drawn
 * at their optimised poses.
 *
 * A finished submap keeps one byte per cell (0 = unknown, 1..255 = probability) cropped to
 * what was seen, which keeps fr079-sized runs well inside the memory budget.
 */
import type { Pose2 } from '../../core/pose.js';
import type { Precomputation } from './branch-and-bound.js';
import { BYTE_TO_MATCH_PROB, type FrozenGrid } from './frozen-grid.js';
import { ProbabilityGrid, UNKNOWN_MATCH_PROB } from './probability-grid.js';
import type { MatchGrid } from './match-grid.js';

export class Submap {
  readonly index: number;
  /** Live grid while active; null once finished. */
  grid: ProbabilityGrid | null;
  frozen: FrozenGrid | null = null;
  /** Node ids inserted into this submap, in order. */
  readonly nodes: number[] = [];
  /** Node whose optimised pose places the submap (the middle node once finished). */
  anchorNode = -1;
  /** Local-frame pose of the anchor node at insertion (the submap moves with it). */
  anchorLocal: Pose2 = { x: 0, y: 0, theta: 0 };
  /** Trajectory length [m] when the first / last scan was inserted. */
  pathStart = 0;
  pathEnd = 0;
  /** Segment (disconnected trajectory piece) the submap belongs to. */
  segment = 0;
  /** Trajectory length [m] at the latest accepted loop closure into this submap (−∞ if none). */
  lastClosurePath = -Infinity;
  /** Insertion counter, also the per-scan stamp of the grid. */
  insertions = 0;
  /** Cached matcher data (built lazily for loop closure, evicted LRU by the engine). */
  cache: { precomp: Precomputation; field: MatchGrid } | null = null;

  constructor(index: number, resolution: number, segment: number) {
    this.index = index;
    this.grid = new ProbabilityGrid(resolution);
    this.segment = segment;
  }

  get finished(): boolean {
    return this.grid === null;
  }

  /** Local-frame centre of what the submap has seen [m]. */
  center(): { x: number; y: number } {
    const f = this.frozen;
    if (f) return { x: f.originX + (f.width * f.resolution) / 2, y: f.originY + (f.height * f.resolution) / 2 };
    const g = this.grid!;
    if (g.empty) return { x: this.anchorLocal.x, y: this.anchorLocal.y };
    return {
      x: g.originX + ((g.minIx + g.maxIx + 1) * g.resolution) / 2,
      y: g.originY + ((g.minIy + g.maxIy + 1) * g.resolution) / 2,
    };
  }

  /** Crops the live grid to its observed cells and stores it as bytes. */
  finish(): void {
    if (!this.grid) return;
    this.frozen = cropToBytes(this.grid);
    this.grid = null;
  }

  /** Bytes-per-cell view of the submap (live or frozen), cropped, for rendering and matching. */
  bytes(): FrozenGrid {
    return this.frozen ?? cropToBytes(this.grid!);
  }

  /** Approximate bytes held. */
  memoryBytes(): number {
    let b = this.frozen ? this.frozen.data.byteLength : 0;
    if (this.grid) b += this.grid.width * this.grid.height * 12 + this.grid.coarse.byteLength;
    if (this.cache) b += this.cache.precomp.memoryBytes() + this.cache.field.values.byteLength;
    return b;
  }
}

/** Float field of a frozen grid for Gauss-Newton refinement. */
export function frozenField(f: FrozenGrid): MatchGrid {
  const values = new Float32Array(f.width * f.height);
  const seen = new Float32Array(f.width * f.height);
  for (let i = 0; i < values.length; i++) {
    const v = f.data[i]!;
    values[i] = BYTE_TO_MATCH_PROB[v]!;
    if (v === 0) seen[i] = NaN;
  }
  return { resolution: f.resolution, originX: f.originX, originY: f.originY, width: f.width, height: f.height, values, outside: UNKNOWN_MATCH_PROB, seen };
}

function cropToBytes(g: ProbabilityGrid): FrozenGrid {
  if (g.empty) return { resolution: g.resolution, originX: g.originX, originY: g.originY, width: 0, height: 0, data: new Uint8Array(0) };
  const w = g.maxIx - g.minIx + 1;
  const h = g.maxIy - g.minIy + 1;
  const data = new Uint8Array(w * h);
  for (let y = 0; y < h; y++) {
    const row = (y + g.minIy) * g.width + g.minIx;
    for (let x = 0; x < w; x++) {
      const l = g.logOdds[row + x]!;
      if (l === l) data[y * w + x] = 1 + Math.round(254 / (1 + Math.exp(-l)));
    }
  }
  return {
    resolution: g.resolution,
    originX: g.originX + g.minIx * g.resolution,
    originY: g.originY + g.minIy * g.resolution,
    width: w,
    height: h,
    data,
  };
}
