/**
 * A submap: a small probability grid built from a run of consecutive scans in the local
 * (scan-matching) frame, rigid once finished (Hess et al. 2016, "Real-time loop closure in
 * 2D LIDAR SLAM", the Cartographer design). The pose graph moves whole submaps; their
 * insides never change after they are finished, so the global map is the submaps drawn
 * at their optimised poses.
 * A finished submap keeps its grid as bytes (frozen-grid.ts).
 */
import type { Pose2 } from '../../core/pose.js';
import type { Precomputation } from './branch-and-bound.js';
import { cropToBytes, type FrozenGrid } from './frozen-grid.js';
import type { MatchGrid } from './match-grid.js';
import { ProbabilityGrid } from './probability-grid.js';

export { frozenField, type FrozenGrid } from './frozen-grid.js';

/** What loop closure and relocalisation match a finished submap with (built lazily, kept LRU). */
export interface SubmapMatcher {
  /** Branch-and-bound max grids. */
  precomp: Precomputation;
  /** Float field for Gauss-Newton refinement. */
  field: MatchGrid;
}

/** Bytes per live-grid cell: log-odds, matching field and insertion stamp (4 each). */
const LIVE_CELL_BYTES = 12;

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
  cache: SubmapMatcher | null = null;
  /** The live grid's branch-and-bound grids and the insertion they were built after (see livePrecomputation). */
  private live: { insertions: number; precomp: Precomputation } | null = null;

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
    this.live = null;
  }

  /**
   * Branch-and-bound grids of the submap as it is now (`make` builds them from its bytes), kept
   * until the next insertion: a lost engine searches the same live submap scan after scan.
   */
  livePrecomputation(make: (g: FrozenGrid) => Precomputation): Precomputation {
    if (this.live?.insertions !== this.insertions) this.live = { insertions: this.insertions, precomp: make(this.bytes()) };
    return this.live.precomp;
  }

  /** Bytes-per-cell view of the submap (live or frozen), cropped, for rendering and matching. */
  bytes(): FrozenGrid {
    return this.frozen ?? cropToBytes(this.grid!);
  }

  /** Approximate bytes held. */
  memoryBytes(): number {
    let b = this.frozen ? this.frozen.data.byteLength : 0;
    if (this.grid) b += this.grid.width * this.grid.height * LIVE_CELL_BYTES + this.grid.coarse.byteLength;
    if (this.cache) b += this.cache.precomp.memoryBytes() + this.cache.field.values.byteLength;
    if (this.live) b += this.live.precomp.memoryBytes();
    return b;
  }
}
