/**
 * The submap life cycle (Hess et al. 2016): two overlapping active submaps take every node's
 * scan; a new one starts when the newer is half full, and the older is finished (frozen,
 * re-anchored at its middle node) when full, so every place is in a finished submap that saw
 * it whole. Also the map segments (a fresh pair of submaps after the engine got lost for
 * good) and the LRU cache of finished submaps' matchers for loop closure.
 */
import type { Pose2 } from '../../core/pose.js';
import { Precomputation } from './branch-and-bound.js';
import { frozenField } from './frozen-grid.js';
import { insertScan } from './insert-scan.js';
import type { GridSlamParams } from './params.js';
import type { PreparedScan } from './scan-points.js';
import { Submap, type SubmapMatcher } from './submap.js';

export type SubmapParams = Pick<
  GridSlamParams,
  'resolution' | 'submapScans' | 'submapPathLength' | 'hitLogOdds' | 'missLogOdds' | 'minLogOdds' | 'maxLogOdds'
>;

/** Submaps whose matcher caches stay in memory (LRU). */
const CACHE_SUBMAPS = 24;

export class SubmapManager {
  /** Every submap, by index. */
  readonly all: Submap[] = [];
  /** Map segment new submaps belong to (counts up each time the engine starts afresh). */
  segment = 0;
  /** The one or two submaps taking insertions, oldest first. */
  private active: Submap[] = [];
  private readonly cacheOrder: Submap[] = [];

  /** localOf(node): the node's local-frame pose (finished submaps are anchored at a node). */
  constructor(
    private readonly P: SubmapParams,
    private readonly localOf: (node: number) => Pose2,
  ) {}

  /** The submap scans are matched against: the older active one (undefined at a segment's start). */
  get matchTarget(): Submap | undefined {
    return this.active[0];
  }

  /**
   * Inserts node `id`'s scan, taken at `local` after `pathLength` metres, into the active
   * submaps, starting and finishing submaps as their life cycle says. Returns the indices of
   * the submaps it went into.
   */
  insert(id: number, local: Pose2, scan: PreparedScan, pathLength: number): number[] {
    const P = this.P;
    const half = Math.max(1, Math.floor(P.submapScans / 2));
    const newest = this.active[this.active.length - 1];
    if (!newest || (this.active.length < 2 && (newest.insertions >= half || pathLength - newest.pathStart >= P.submapPathLength / 2))) {
      const s = new Submap(this.all.length, P.resolution, this.segment);
      s.pathStart = pathLength;
      s.anchorLocal = { ...local };
      s.anchorNode = id;
      this.all.push(s);
      this.active.push(s);
    }
    const into: number[] = [];
    for (const s of this.active) {
      s.insertions++;
      insertScan(s.grid!, local, scan.hits, scan.clears, s.insertions, P);
      s.nodes.push(id);
      s.pathEnd = pathLength;
      into.push(s.index);
    }
    const oldest = this.active[0]!;
    if (this.active.length === 2 && (oldest.insertions >= P.submapScans || pathLength - oldest.pathStart >= P.submapPathLength)) {
      this.finish(oldest);
      this.active.shift();
    }
    return into;
  }

  /** Finishes the active submaps and starts a new, disconnected segment (the old map stays untouched). */
  startSegment(): void {
    for (const s of this.active) this.finish(s);
    this.active = [];
    this.segment++;
  }

  /** The finished submap's matchers for loop closure, built on first use and kept LRU. */
  matcher(s: Submap): SubmapMatcher {
    if (!s.cache) {
      const f = s.frozen!;
      s.cache = { precomp: new Precomputation(f), field: frozenField(f) };
      this.cacheOrder.push(s);
      while (this.cacheOrder.length > CACHE_SUBMAPS) {
        const evicted = this.cacheOrder.shift()!;
        evicted.cache = null;
      }
    } else {
      const i = this.cacheOrder.indexOf(s);
      if (i >= 0) {
        this.cacheOrder.splice(i, 1);
        this.cacheOrder.push(s);
      }
    }
    return s.cache;
  }

  /** Approximate bytes held by the submaps and their caches. */
  memoryBytes(): number {
    let b = 0;
    for (const s of this.all) b += s.memoryBytes();
    return b;
  }

  /** Freezes the submap and re-anchors it at its middle node, the one that best places all of it. */
  private finish(s: Submap): void {
    s.finish();
    const mid = s.nodes[Math.floor(s.nodes.length / 2)]!;
    s.anchorNode = mid;
    s.anchorLocal = { ...this.localOf(mid) };
  }
}
