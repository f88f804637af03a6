/**
 * Closures that would join what the graph does not yet hold together (two map segments, or a
 * loop longer than the graph horizon) wait for a second verified match that agrees on the place.
 */
import { between, compose, type Pose2 } from '../../core/pose.js';
import type { SearchWindow } from './match-grid.js';
import type { PoseEdge } from './pose-graph.js';
import type { Submap } from './submap.js';
import type { TrajectoryNode } from './trajectory.js';

/**
 * A closure searched with the whole loop-closure window (within a segment after a loop longer
 * than the graph horizon, or joining segments no graph path joins) waits for a second one that
 * agrees on the place of the second node (within these [m], [rad]; see FarClosures.offer),
 * from a node this far along the path [m] from the first: one verified match in a 4 m window
 * still finds a corridor's twin (ACES 'stream' seed 2: a loop closed 0.77 m along a corridor,
 * revisits 0.44 m; fr079 'kidnap' seed 2: two segments joined 15.6 m and 180° off), two
 * independent ones seldom.
 */
const JOIN_AGREE_LINEAR = 0.3;
const JOIN_AGREE_ANGULAR = (4 * Math.PI) / 180;
const JOIN_MIN_SEPARATION = 0.5;
/** Unconfirmed joins kept (the oldest is forgotten). */
const JOIN_CANDIDATES = 8;
/**
 * A waiting closure is tested where it puts each later node (see FarClosures.toConfirm): within
 * this window, twice the agreement tolerance, so that a true one is confirmed wherever the
 * graph still places the unjoined part. Tried until the node is this far along the path [m].
 */
export const CONFIRM_WINDOW: SearchWindow = { linear: 2 * JOIN_AGREE_LINEAR, angular: 2 * JOIN_AGREE_ANGULAR };
const CONFIRM_WITHIN_PATH = 6;

export type LoopEdge = Omit<PoseEdge, 'enabled' | 'kind'>;

interface JoinCandidate {
  edge: LoopEdge;
  segments: string;
  path: number;
  /** The submap it matched in. */
  submap: Submap;
}

/** A waiting closure to test at a later node: in which submap, and where it puts the node (submap frame). */
export interface Confirmation {
  submap: Submap;
  predicted: Pose2;
}


/** Closures searched with the whole window, each waiting for a second that agrees (see JOIN_AGREE_LINEAR). */
export class FarClosures {
  private waiting: JoinCandidate[] = [];

  /**
   * A verified closure `edge` (anchor node → node) in the part of the graph named `segments`
   * (a segment, or a pair of them), with the graph's poses and the path length at the node:
   * the earlier closure it agrees with (both then become edges), or null when none does yet
   * (this one waits). Two closures agree when they put this node at the same place in the
   * first one's anchor frame, each through its own edge and the graph's relative poses: where
   * the graph places the whole (a segment no path joins may drift) does not enter.
   */
  offer(edge: LoopEdge, segments: string, poses: readonly Pose2[], path: number, submap: Submap): LoopEdge | null {
    const agreeing = this.waiting.find((j) => {
      if (j.segments !== segments || Math.abs(path - j.path) < JOIN_MIN_SEPARATION) return false;
      const viaFirst = compose(j.edge.z, between(poses[j.edge.to]!, poses[edge.to]!));
      const viaThis = compose(between(poses[j.edge.from]!, poses[edge.from]!), edge.z);
      const d = between(viaFirst, viaThis);
      return Math.hypot(d.x, d.y) <= JOIN_AGREE_LINEAR && Math.abs(d.theta) <= JOIN_AGREE_ANGULAR;
    });
    if (agreeing) {
      this.waiting = this.waiting.filter((j) => j.segments !== segments);
      return agreeing.edge;
    }
    this.waiting.push({ edge, segments, path, submap });
    if (this.waiting.length > JOIN_CANDIDATES) this.waiting.shift();
    return null;
  }

  /**
   * The waiting closures a node (`id`, `path` metres along, in `segment`) can confirm: each one
   * whose second node is in that segment, from JOIN_MIN_SEPARATION to CONFIRM_WITHIN_PATH along
   * the path, with where it puts the node in its submap's frame (its anchor's local pose, its
   * edge, then the graph's motion since its node: all within the node's own segment).
   * Unjoined, the graph's own placement of the node may be metres off; this is where the first
   * closure says the node must be if it was right.
   */
  toConfirm(id: number, segment: number, path: number, nodes: readonly TrajectoryNode[], poses: readonly Pose2[]): Confirmation[] {
    const out: Confirmation[] = [];
    for (const j of this.waiting) {
      const along = path - j.path;
      if (nodes[j.edge.to]!.segment !== segment || along < JOIN_MIN_SEPARATION || along > CONFIRM_WITHIN_PATH) continue;
      const anchor = nodes[j.edge.from]!;
      out.push({ submap: j.submap, predicted: compose(anchor.local, compose(j.edge.z, between(poses[j.edge.to]!, poses[id]!))) });
    }
    return out;
  }
}

