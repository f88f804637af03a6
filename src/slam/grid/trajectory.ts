/**
 * The trajectory GridSlam keeps: pose-graph nodes (the scans that were inserted into submaps),
 * every scan's pose relative to its node, and the pose graph with an adjacency list of its
 * acting edges for graph distances. The insert stage adds nodes here; loop closure adds
 * edges; the optimiser moves the graph's poses, and with them every scan and submap.
 */
import { between, compose, inverse, type Pose2 } from '../../core/pose.js';
import type { GridSlamParams } from './params.js';
import { PoseGraph, type PoseEdge } from './pose-graph.js';
import type { Submap } from './submap.js';

export interface TrajectoryNode {
  /** Pose in the local (scan-matching) frame when the node was made. */
  local: Pose2;
  stamp: number;
  /** Trajectory length [m] in the local frame when the node was made. */
  path: number;
  /** Map segment (disconnected trajectory piece) the node belongs to. */
  segment: number;
  /** Points for loop closure search (robot frame, packed). */
  points: Float64Array;
  /** Submaps this node was inserted into. */
  submaps: number[];
}

/** A new node: everything but the submaps it goes into (the submap manager says). */
export type NewNode = Omit<TrajectoryNode, 'submaps'>;

/**
 * Information [1/m²], [1/rad²] of the edge joining a new map segment to the old one: enough to
 * keep the graph connected (solvable) while letting either side move freely.
 */
const WEAK_EDGE_INFO = 1e-4;

export type NodeParams = Pick<GridSlamParams, 'odomSigmaXY' | 'odomSigmaTheta' | 'nodeDistance' | 'nodeAngle' | 'nodeTime'>;

/** A node is made after this much motion from the last one, or time (Cartographer's motion filter). */
export function nodeDue(last: TrajectoryNode, local: Pose2, stamp: number, P: NodeParams): boolean {
  const rel = between(last.local, local);
  return Math.hypot(rel.x, rel.y) >= P.nodeDistance || Math.abs(rel.theta) >= P.nodeAngle || stamp - last.stamp >= P.nodeTime;
}

export class Trajectory {
  readonly graph = new PoseGraph();
  readonly nodes: TrajectoryNode[] = [];
  /** Per node: [neighbour, edge length m] over the acting odometry and loop edges. */
  readonly adjacency: [number, number][][] = [];
  /** Per scan: reference node and offset from it in the local frame. */
  private readonly scanNode: number[] = [];
  private readonly scanOffset: Pose2[] = [];

  constructor(private readonly P: NodeParams) {}

  get lastNode(): TrajectoryNode | undefined {
    return this.nodes[this.nodes.length - 1];
  }

  get scanCount(): number {
    return this.scanNode.length;
  }

  /**
   * Appends a node (and its scan) after the last one, placed in the graph by the local-frame
   * step from it: an odometry edge within a segment, a weak edge into a new one. Returns its id.
   */
  addNode(n: NewNode): number {
    const P = this.P;
    const id = this.nodes.length;
    const prev = id > 0 ? this.nodes[id - 1]! : null;
    if (!prev) this.graph.addNode({ ...n.local });
    else {
      const z = between(prev.local, n.local);
      this.graph.addNode(compose(this.graph.poses[id - 1]!, z));
      const sameSegment = prev.segment === n.segment;
      const edge = this.graph.addEdge({
        from: id - 1,
        to: id,
        z,
        infoXY: sameSegment ? 1 / (P.odomSigmaXY * P.odomSigmaXY) : WEAK_EDGE_INFO,
        infoTheta: sameSegment ? 1 / (P.odomSigmaTheta * P.odomSigmaTheta) : WEAK_EDGE_INFO,
        huber: 0,
        kind: sameSegment ? 'odom' : 'weak',
      });
      this.link(edge);
    }
    this.nodes.push({ ...n, local: { ...n.local }, submaps: [] });
    this.scanNode.push(id);
    this.scanOffset.push({ x: 0, y: 0, theta: 0 });
    return id;
  }

  /** Adds a loop edge (acting at once) and links it for graph distances. */
  addLoopEdge(e: Omit<PoseEdge, 'enabled' | 'kind'>): PoseEdge {
    const edge = this.graph.addEdge({ ...e, kind: 'loop' });
    this.link(edge);
    return edge;
  }

  /** Records a scan that made no node: its pose is kept relative to the last node. */
  recordScan(local: Pose2): void {
    const ref = this.nodes.length - 1;
    this.scanNode.push(ref);
    this.scanOffset.push(between(this.nodes[ref]!.local, local));
  }

  /** Map-frame pose of scan `i` (its node's optimised pose ⊕ the offset); the origin before any scan. */
  scanPose(i: number): Pose2 {
    if (i < 0) return { x: 0, y: 0, theta: 0 };
    return compose(this.graph.poses[this.scanNode[i]!]!, this.scanOffset[i]!);
  }

  /** The submap's transform local → map: its anchor node's optimised pose ⊕ inverse(local pose). */
  submapToMap(s: Submap): Pose2 {
    const a = s.finished ? s.anchorNode : s.nodes[s.nodes.length - 1]!;
    return compose(this.graph.poses[a]!, inverse(this.nodes[a]!.local));
  }

  /** Weak edges join segments only to keep the graph solvable: no path runs through them. */
  private link(e: PoseEdge): void {
    if (e.kind === 'weak') return;
    const len = Math.hypot(e.z.x, e.z.y);
    (this.adjacency[e.from] ??= []).push([e.to, len]);
    (this.adjacency[e.to] ??= []).push([e.from, len]);
  }
}
