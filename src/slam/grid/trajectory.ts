/**
 * The trajectory GridSlam keeps: pose-graph nodes (the scans that were inserted into submaps),
 * every scan's pose relative to its node, and the pose graph with an adjacency list of its
 * acting edges for graph distances. The insert stage adds nodes here; loop closure adds
 * edges; the optimiser moves the graph's poses, and with them every scan and submap.
 */
import { motionTwist, twistPose } from '../../core/deskew.js';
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
 * How the step to a new node is known, when not by scans that odometry confirmed: the scans alone
 * decided ('scan-only': odometry overruled, frozen or implausible), or the robot was found again
 * after being lost ('relocalised'). Such an edge carries only what the map pinned (`information`:
 * the last match's, local frame; a corridor's axis stays free), so a loop closure that disagrees
 * can move it; a relocalised one also gives way under a Huber kernel and is no path for graph
 * distances (closures after it search their widest window).
 */
export interface StepDoubt {
  kind: 'scan-only' | 'relocalised';
  information: Float64Array | null;
}

/**
 * Information [1/m²], [1/rad²] of the edge joining a new map segment to the old one: enough to
 * keep the graph connected (solvable) while letting either side move freely.
 */
const WEAK_EDGE_INFO = 1e-4;
/** A doubtful step's least-pinned direction keeps at least this σ [m] (the graph stays solvable). */
const DOUBT_MAX_SIGMA = 2;
/** Without a match to say what is pinned, a doubtful step is known to this σ [m] in every direction. */
const DOUBT_BLIND_SIGMA = 0.5;

export type NodeParams = Pick<GridSlamParams, 'odomSigmaXY' | 'odomSigmaTheta' | 'nodeDistance' | 'nodeAngle' | 'nodeTime' | 'huberDelta'>;

/**
 * The information of a doubtful step in the edge's error frame (the new node's): the match's
 * translation information rotated into the node's frame and scaled so its best-pinned direction
 * has σ = odomSigmaXY, its worst at most DOUBT_MAX_SIGMA; rotation as a plain odometry edge.
 */
export function doubtInformation(doubt: StepDoubt, theta: number, P: NodeParams): Float64Array {
  const out = new Float64Array(9);
  out[8] = 1 / (P.odomSigmaTheta * P.odomSigmaTheta);
  const H = doubt.information;
  const strong = 1 / (P.odomSigmaXY * P.odomSigmaXY);
  const floor = 1 / (DOUBT_MAX_SIGMA * DOUBT_MAX_SIGMA);
  if (!H) {
    out[0] = out[4] = 1 / (DOUBT_BLIND_SIGMA * DOUBT_BLIND_SIGMA);
    return out;
  }
  // R(θ)ᵀ H_xy R(θ): the local-frame translation information seen from the node's own axes.
  const c = Math.cos(theta), s = Math.sin(theta);
  const a = H[0]!, b = H[1]!, d = H[4]!;
  const xx = c * c * a + 2 * c * s * b + s * s * d;
  const yy = s * s * a - 2 * c * s * b + c * c * d;
  const xy = -c * s * a + (c * c - s * s) * b + c * s * d;
  const maxEigen = (xx + yy) / 2 + Math.sqrt(Math.max(0, ((xx - yy) * (xx - yy)) / 4 + xy * xy));
  if (!(maxEigen > 0)) {
    out[0] = out[4] = floor;
    return out;
  }
  const k = strong / maxEigen;
  out[0] = Math.max(floor, k * xx);
  out[4] = Math.max(floor, k * yy);
  out[1] = out[3] = k * xy;
  return out;
}

/** A node is made after this much motion from the last one, or time (Cartographer's motion filter). */
export function nodeDue(last: TrajectoryNode, local: Pose2, stamp: number, P: NodeParams): boolean {
  const rel = between(last.local, local);
  return Math.hypot(rel.x, rel.y) >= P.nodeDistance || Math.abs(rel.theta) >= P.nodeAngle || stamp - last.stamp >= P.nodeTime;
}

/** A correction of the kept scans' chain larger than this [m], [rad] is a jump, not drift (see bridgeKept). */
const BRIDGE_MAX_METRES = 1;
const BRIDGE_MAX_RADIANS = Math.PI / 4;
/** Kept scans remembered for the map to place (the most recent): a longer run of them is a lost robot, placed by its new segment. */
const MAX_UNPLACED = 12;

/** A scan kept off the map: its points (robot frame, packed), and where a verified wide search found it, if one did (local frame). */
export interface KeptScan {
  scan: number;
  points: Float64Array;
  found?: Pose2;
}

export class Trajectory {
  readonly graph = new PoseGraph();
  readonly nodes: TrajectoryNode[] = [];
  /** Per node: [neighbour, edge length m] over the acting odometry and loop edges. */
  readonly adjacency: [number, number][][] = [];
  /** Per scan: reference node and offset from it in the local frame. */
  private readonly scanNode: number[] = [];
  private readonly scanOffset: Pose2[] = [];
  /** The last scan a match placed (local frame, stamp), and the scans kept on a prediction since (index, stamp). */
  private lastMatched: { local: Pose2; stamp: number } | null = null;
  private kept: { scan: number; stamp: number }[] = [];
  /** Scans kept off the map since the last clear match, with their points (robot frame): the map may place them later. */
  private unplaced: KeptScan[] = [];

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
  addNode(n: NewNode, doubt: StepDoubt | null = null): number {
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
        ...(sameSegment && doubt ? { info: doubtInformation(doubt, n.local.theta, P) } : {}),
        huber: sameSegment && doubt?.kind === 'relocalised' ? P.huberDelta : 0,
        kind: sameSegment ? 'odom' : 'weak',
      });
      if (!(doubt?.kind === 'relocalised')) this.link(edge);
    }
    this.nodes.push({ ...n, local: { ...n.local }, submaps: [] });
    this.scanNode.push(id);
    this.scanOffset.push({ x: 0, y: 0, theta: 0 });
    this.lastMatched = { local: { ...n.local }, stamp: n.stamp };
    this.kept = [];
    return id;
  }

  /** Adds a loop edge (acting at once) and links it for graph distances. */
  addLoopEdge(e: Omit<PoseEdge, 'enabled' | 'kind'>): PoseEdge {
    const edge = this.graph.addEdge({ ...e, kind: 'loop' });
    this.link(edge);
    return edge;
  }

  /**
   * Records a scan that made no node: its pose is kept relative to the last node. `matched`
   * says whether a match placed it or it was kept on a prediction (see bridgeKept).
   */
  recordScan(local: Pose2, stamp: number, matched: boolean, kept?: { points: Float64Array; found?: Pose2 }): void {
    const ref = this.nodes.length - 1;
    if (matched) {
      this.lastMatched = { local: { ...local }, stamp };
      this.kept = [];
    } else this.kept.push({ scan: this.scanNode.length, stamp });
    if (!matched && kept) {
      this.unplaced.push({ scan: this.scanNode.length, points: kept.points.slice(), found: kept.found && { ...kept.found } });
      if (this.unplaced.length > MAX_UNPLACED) this.unplaced.shift();
    }
    this.scanNode.push(ref);
    this.scanOffset.push(between(this.nodes[ref]!.local, local));
  }

  /**
   * A scan matched at `matched` where the chain of predictions since the last match put it at
   * `predicted` (local frame, both at `stamp`): the scans kept on that chain in between (a
   * repeated scan, a rejected match, a held scan's guess) share the chain's error, so each is
   * moved by its share of the correction by time, as one smooths a dead-reckoned stretch between
   * two fixes. Without this a repeated scan keeps the odometry's whole error (Intel `real` seed 4,
   * scan 149: 18.8°) and the next scan takes it back. A correction beyond BRIDGE_MAX is no chain
   * error but a relocalisation's jump: the kept scans stay.
   */
  bridgeKept(predicted: Pose2, matched: Pose2, stamp: number): void {
    const g = this.lastMatched;
    const kept = this.kept;
    this.kept = [];
    if (!g || kept.length === 0) return;
    const correction = compose(between(g.local, matched), inverse(between(g.local, predicted)));
    if (Math.hypot(correction.x, correction.y) > BRIDGE_MAX_METRES || Math.abs(correction.theta) > BRIDGE_MAX_RADIANS) return;
    const twist = motionTwist(correction, 1);
    const span = stamp - g.stamp;
    kept.forEach((k, i) => {
      const share = span > 0 ? Math.min(1, Math.max(0, (k.stamp - g.stamp) / span)) : (i + 1) / (kept.length + 1);
      const ref = this.scanNode[k.scan]!;
      const pose = compose(this.nodes[ref]!.local, this.scanOffset[k.scan]!);
      const moved = compose(g.local, compose(twistPose(twist, share), between(g.local, pose)));
      this.scanOffset[k.scan] = between(this.nodes[ref]!.local, moved);
    });
  }

  /**
   * Scans `fromScan` on (those kept since the engine began to fail) are placed from node `node`
   * instead (the first of a new segment, or the node where a relocalisation was confirmed): the
   * odometry between them and it is as the local frame has it, and the event that lost the
   * engine came before them. `correction` (local frame, applied on the left) moves them first:
   * the jump a relocalisation made, for scans after a carry that followed the odometry's chain.
   * A later join moves them with the segment they were seen in, not with the one they could not
   * be matched to.
   */
  rereference(fromScan: number, node: number, correction?: Pose2): void {
    const to = this.nodes[node]!.local;
    for (let i = Math.max(0, fromScan); i < this.scanNode.length; i++) {
      const ref = this.scanNode[i]!;
      if (ref >= node) continue;
      const local = compose(this.nodes[ref]!.local, this.scanOffset[i]!);
      this.scanOffset[i] = between(to, correction ? compose(correction, local) : local);
      this.scanNode[i] = node;
    }
  }

  /** The scans kept off the map since this was last asked (see recordScan), oldest first. */
  takeUnplaced(): KeptScan[] {
    const u = this.unplaced;
    this.unplaced = [];
    return u;
  }

  /** Local-frame pose of scan `i` as the trajectory has it now. */
  scanLocal(i: number): Pose2 {
    const ref = this.scanNode[i]!;
    return compose(this.nodes[ref]!.local, this.scanOffset[i]!);
  }

  /**
   * Puts scan `i` (one that made no node) at `local` in the local frame of node `node`'s segment,
   * relative to that node from now on (by default the node it hangs from already).
   */
  placeScan(i: number, local: Pose2, node = this.scanNode[i]!): void {
    this.scanNode[i] = node;
    this.scanOffset[i] = between(this.nodes[node]!.local, local);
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
