/**
 * Graph distance for loop-closure windows: how far the robot travelled between two nodes,
 * taking the loop edges already closed as shortcuts. The uncertainty of a node relative to a
 * submap grows with it, so the search window does too.
 */
import { MinHeap } from '../../core/heap.js';

/** A set of nodes the distance is wanted to (a submap: the nearest of its nodes counts). */
export interface DistanceTarget {
  index: number;
  nodes: readonly number[];
}

/** Dijkstra with scratch kept between searches (searches run every metre or so). */
export class GraphDistances {
  private dist = new Float64Array(0);
  private readonly heap = new MinHeap();

  /**
   * Distance [m] from node `source` to each target's nearest node over `adjacency` (per node:
   * [neighbour, edge length m]) among `nodeCount` nodes. Stops once every target is reached or
   * beyond maxDist; unreached targets are absent from the result.
   */
  compute(adjacency: readonly (readonly [number, number][] | undefined)[], nodeCount: number, source: number, maxDist: number, targets: readonly DistanceTarget[]): Map<number, number> {
    const want = new Map<number, number[]>();
    for (const t of targets) for (const m of t.nodes) (want.get(m) ?? want.set(m, []).get(m)!).push(t.index);
    let remaining = targets.length;
    if (this.dist.length < nodeCount) this.dist = new Float64Array(Math.max(nodeCount, 2 * this.dist.length)).fill(Infinity);
    const dist = this.dist;
    const heap = this.heap;
    const touched: number[] = [source];
    dist[source] = 0;
    heap.clear();
    heap.push(source, 0);
    const out = new Map<number, number>();
    while (heap.size > 0) {
      const d = heap.topKey();
      const v = heap.pop();
      if (d > dist[v]!) continue;
      const hit = want.get(v);
      if (hit) {
        for (const si of hit) {
          if (!out.has(si)) {
            out.set(si, d);
            remaining--;
          }
        }
        want.delete(v);
        if (remaining === 0) break;
      }
      const adj = adjacency[v];
      if (!adj) continue;
      for (let k = 0; k < adj.length; k++) {
        const [w, len] = adj[k]!;
        const nd = d + len;
        if (nd <= maxDist && nd < dist[w]!) {
          if (dist[w] === Infinity) touched.push(w);
          dist[w] = nd;
          heap.push(w, nd);
        }
      }
    }
    for (const t of touched) dist[t] = Infinity;
    return out;
  }
}
