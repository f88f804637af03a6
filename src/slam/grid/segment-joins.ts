/**
 * Map segments and their joins: which segments loop closures have joined (union-find), and the
 * rigid move that brings a part of the graph onto another when a closure first joins them.
 */
import { compose, inverse } from '../../core/pose.js';
import type { PoseEdge } from './pose-graph.js';
import type { Trajectory } from './trajectory.js';

/** Which map segments closures have joined (union-find over segment ids). */
export class SegmentJoins {
  private readonly parent: number[] = [];

  private root(a: number): number {
    let r = a;
    while ((this.parent[r] ?? r) !== r) r = this.parent[r]!;
    // Path halving would do; full compression keeps later finds at one step.
    let x = a;
    while (x !== r) {
      const next = this.parent[x] ?? x;
      this.parent[x] = r;
      x = next;
    }
    return r;
  }

  join(a: number, b: number): void {
    const ra = this.root(a), rb = this.root(b);
    if (ra !== rb) this.parent[Math.max(ra, rb)] = Math.min(ra, rb);
  }

  joined(a: number, b: number): boolean {
    return this.root(a) === this.root(b);
  }

  /** The segment whose id names a's joined part (the smallest id in it: segment 0's part holds the gauge). */
  rootOf(a: number): number {
    return this.root(a);
  }
}

/**
 * Moves one part of the graph (every node whose segment `inPart` names, the edge's one end in it)
 * rigidly so that loop edge `edge` holds exactly, before the edge acts. Two parts no path
 * joined have no relative pose to keep: the join says it, and a rigid move satisfies every
 * edge within the moved part too. Left to the optimiser, a join tens of degrees off (ACES kidnap
 * seed 3: 65°) is a far non-linear step that ten iterations under a Huber kernel bend instead.
 */
export function alignJoinedPart(edge: Pick<PoseEdge, 'from' | 'to' | 'z'>, trajectory: Trajectory, inPart: (segment: number) => boolean): void {
  const poses = trajectory.graph.poses;
  const nodes = trajectory.nodes;
  const from = poses[edge.from]!, to = poses[edge.to]!;
  // The move T that puts the edge's moving end where the other end and z say.
  const T = inPart(nodes[edge.to]!.segment) ? compose(compose(from, edge.z), inverse(to)) : compose(compose(to, inverse(edge.z)), inverse(from));
  for (let i = 0; i < nodes.length; i++) if (inPart(nodes[i]!.segment)) poses[i] = compose(T, poses[i]!);
}
