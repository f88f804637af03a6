/**
 * GridSlam's loop-closure stage, run every few nodes within a budget: the newest node is
 * matched against finished submaps near it (nearest first, the others in rotation), each
 * within a window sized by the graph distance between them, and every candidate must pass
 * verifyClosure. Accepted closures become loop edges waiting for the optimiser.
 */
import { between, compose, inverse, type Pose2 } from '../../core/pose.js';
import { GraphDistances } from './graph-distance.js';
import { verifyClosure } from './loop-closure.js';
import type { SearchWindow } from './match-grid.js';
import type { GridSlamParams } from './params.js';
import type { Submap } from './submap.js';
import type { SubmapManager } from './submaps.js';
import type { Trajectory, TrajectoryNode } from './trajectory.js';
import { alignJoinedPart, SegmentJoins } from './segment-joins.js';
import { CONFIRM_WINDOW, FarClosures, type LoopEdge } from './far-closures.js';
import { agreementAt, cellMapOf, cellMapOfFrozen, mapsDisagree, type MapAgreement, type PlacedMap } from './map-agreement.js';
import { matchFields } from './probability-grid.js';
import { mostAlike, scanProfile, viewDistance, viewProfile } from './place-key.js';

export interface ClosureCandidate {
  submap: Submap;
  /** Distance [m] from the node to the submap's centre in the map frame. */
  distance: number;
}

/** Why closure candidates failed (searches without a match count as no-match), and how many were tried. */
export interface ClosureStats {
  'no-match': number;
  'low-score': number;
  degenerate: number;
  'too-far': number;
  ambiguous: number;
  /** Two agreeing matches would join two map parts that disagree where both have seen (map-agreement.ts). */
  'maps-disagree': number;
  residual: number;
  tried: number;
  /** Searches at any heading (across parts no join tied, and global ones): each costs about 70 searches within the caps (fr079). */
  anyHeading: number;
}

/** A node with fewer closure points than this (x, y pairs) is not searched: too little to verify. */
const MIN_CLOSURE_POINTS = 10;
/** Stands in for a zero window growth rate: the windows then never reach their caps by graph distance. */
const MIN_GROWTH_RATE = 1e-9;

/**
 * Finished submaps worth searching for `node` (at `nodePose` in the map frame), nearest first:
 * not one it was inserted into, not one it was just tied to (closureCooldown), and within
 * closureMaxDistance of their centre.
 */
export function closureCandidates(
  node: TrajectoryNode,
  nodePose: Pose2,
  submaps: readonly Submap[],
  toMap: (s: Submap) => Pose2,
  P: Pick<GridSlamParams, 'closureCooldown' | 'closureMaxDistance'>,
): ClosureCandidate[] {
  const out: ClosureCandidate[] = [];
  for (const s of submaps) {
    if (!s.finished || s.frozen!.width === 0) continue;
    if (node.submaps.includes(s.index)) continue;
    // Just tied to this submap: another closure a few nodes on adds little and costs a search.
    if (node.path - s.lastClosurePath < P.closureCooldown) continue;
    const T = toMap(s);
    const c = s.center();
    const cx = T.x + Math.cos(T.theta) * c.x - Math.sin(T.theta) * c.y;
    const cy = T.y + Math.sin(T.theta) * c.x + Math.cos(T.theta) * c.y;
    const distance = Math.hypot(cx - nodePose.x, cy - nodePose.y);
    if (distance <= P.closureMaxDistance) out.push({ submap: s, distance });
  }
  return out.sort((a, b) => a.distance - b.distance);
}

/**
 * Search half-windows for a node `graphDistance` metres (through the graph) from the submap:
 * small right after a closure, wide after a long loop, capped. Across segments that no graph
 * path joins yet (a segment starts where the engine lost itself: after a pick-up, at a guess of
 * where it was put down), the linear cap and any heading: the guess may be turned round. Parts a
 * join has tied (`samePart`) are placed by the graph like one segment: the caps of both windows.
 * (Searched at any heading, fr079 `kidnap` seed 2 spent 11.7 s of its 110 s on 88 such searches.)
 */
export function closureWindow(graphDistance: number, samePart: boolean, P: GridSlamParams): SearchWindow {
  if (Number.isFinite(graphDistance)) {
    return {
      linear: Math.min(P.closureWindowMax, P.closureWindowBase + P.closureWindowPerMetre * graphDistance),
      angular: Math.min(P.closureAngularWindow, P.closureAngularBase + P.closureAngularPerMetre * graphDistance),
    };
  }
  return { linear: P.closureWindowMax, angular: samePart ? P.closureAngularWindow : Math.PI };
}

/** The window of a search from a node of segment `nodeSegment` in a submap of `submapSegment`: by the part they are in (segments joins tied count as one). */
export function partWindow(graphDistance: number, submapSegment: number, nodeSegment: number, joins: SegmentJoins, P: GridSlamParams): SearchWindow {
  return closureWindow(graphDistance, joins.joined(submapSegment, nodeSegment), P);
}

/** Graph distance [m] beyond which both windows are at their caps (no need to search farther). */
export function closureHorizon(P: GridSlamParams): number {
  return Math.max(
    (P.closureWindowMax - P.closureWindowBase) / Math.max(MIN_GROWTH_RATE, P.closureWindowPerMetre),
    (P.closureAngularWindow - P.closureAngularBase) / Math.max(MIN_GROWTH_RATE, P.closureAngularPerMetre),
  );
}

/** When to search (about once per closureEveryMetres, or every closureEveryNodes nodes) and which candidates. */
export class ClosureScheduler {
  private nodesSinceSearch = 0;
  private pathAtSearch = 0;
  private cursor = 0;

  constructor(private readonly P: Pick<GridSlamParams, 'closureEveryNodes' | 'closureEveryMetres' | 'closureSubmapsPerSearch'>) {}

  /** A node was added after `pathLength` metres: true when a search is due now (the budget restarts). */
  nodeAdded(pathLength: number): boolean {
    this.nodesSinceSearch++;
    const due = this.nodesSinceSearch >= this.P.closureEveryNodes || (this.nodesSinceSearch > 0 && pathLength - this.pathAtSearch >= this.P.closureEveryMetres);
    if (due) {
      this.nodesSinceSearch = 0;
      this.pathAtSearch = pathLength;
    }
    return due;
  }

  /** The nearest candidate, then the next ones in rotation, so every nearby submap gets tried over time. */
  pick<T>(candidates: readonly T[]): T[] {
    if (candidates.length === 0) return [];
    const tries: T[] = [candidates[0]!];
    for (let k = 1; k < this.P.closureSubmapsPerSearch && k < candidates.length; k++) {
      this.cursor = (this.cursor + 1) % (candidates.length - 1);
      const c = candidates[1 + this.cursor]!;
      if (!tries.includes(c)) tries.push(c);
    }
    return tries;
  }
}

/** A search placed by something other than the graph: its centre (submap frame), window, and any stricter share of points on walls. */
interface Placed {
  predicted: Pose2;
  window: SearchWindow;
  minHitShare?: number;
}

/**
 * Segments no graph path joins are placed by weak edges only: the graph's guess of where one
 * lies in another may be metres and any angle off (a carried robot turned while it was in the
 * air), so a closure near that guess never comes. Every this many closure searches, while the
 * node's segment is not joined to every other, the finished submaps of the segments it is not
 * joined to are searched around the node that looks most like this one (place-key.ts), within
 * the loop-closure cap at any heading: Cartographer's global constraint search, led by place
 * recognition. Whole submaps searched in rotation instead (one per search) mostly looked where
 * the robot was not (fr079 'kidnap' seed 2: revisits 0.52 → 0.076 m), and each cost a submap up
 * to 30 m across. What it finds waits for a second closure like any other join. (A window
 * search costs 0.05–0.35 s on ACES. The whole-submap searches waited twice as long after each
 * that found nothing, to spare CPU, and so missed the few metres where a segment met another;
 * window searches every fourth time against window searches with that back-off: Intel
 * 'kidnap' seed 1 revisits 1.67 m against 3.05 m at 25.1 s CPU against 22.5 s, seed 2 0.234 m
 * against 0.261 m at 13.3 s against 19.5 s.)
 */
const GLOBAL_EVERY = 4;
/**
 * A global search tries many more poses than a closure near the graph's guess (any heading, and
 * a node that merely looks alike): the more poses tried, the better the best lookalike scores,
 * so its match must put more of its points on walls than closureMinHitShare asks of the others
 * (Cartographer likewise asks global localisation for a higher score). ACES 'turn' seed 2 joined
 * two segments 180° turned round in a corridor at 0.873, confirmed 2 m on at 0.882 (revisits
 * 0.92 → 20 m); true global finds on Intel and fr079 scored 0.93–1.00.
 */
const GLOBAL_MIN_HIT_SHARE = 0.9;

/** The stage's state: schedule, statistics and the closures found since the last optimisation. */
export class LoopCloser {
  readonly stats: ClosureStats = { 'no-match': 0, 'low-score': 0, degenerate: 0, 'too-far': 0, ambiguous: 0, 'maps-disagree': 0, residual: 0, tried: 0, anyHeading: 0 };
  /** Loop edges acting now (accepted, not dropped by the optimiser). */
  accepted = 0;
  /** Candidates that failed verification, plus loop edges the optimiser dropped. */
  rejected = 0;
  /** Closures added since the last optimisation. */
  pending = 0;
  readonly schedule: ClosureScheduler;
  private readonly distances = new GraphDistances();
  private readonly far = new FarClosures();
  private readonly joins = new SegmentJoins();
  private searchesSinceGlobal = 0;
  /** What this search has to tell the user (see search). */
  private notes: string[] = [];
  /** View profiles of nodes in finished submaps (`submap:node`), cast when first compared. */
  private readonly views = new Map<string, Float32Array>();

  constructor(private readonly P: GridSlamParams) {
    this.schedule = new ClosureScheduler(P);
  }

  /**
   * Searches closures for node `id` against the finished submaps near it, adding loop edges for
   * those verified. Returns what the user should hear of (a join refused), usually nothing.
   */
  search(id: number, trajectory: Trajectory, submaps: SubmapManager): string[] {
    this.notes = [];
    const node = trajectory.nodes[id]!;
    if (node.points.length < 2 * MIN_CLOSURE_POINTS) return this.notes;
    // Waiting closures first, each tested where it puts this node: the graph cannot say where an unjoined part is.
    for (const c of this.far.toConfirm(id, node.segment, node.path, trajectory.nodes, trajectory.graph.poses)) {
      this.tryClosure(id, c.submap, Infinity, trajectory, submaps, { predicted: c.predicted, window: CONFIRM_WINDOW });
    }
    this.globalSearch(id, trajectory, submaps);
    const candidates = closureCandidates(node, trajectory.graph.poses[id]!, submaps.all, (s) => trajectory.submapToMap(s), this.P);
    const tries = this.schedule.pick(candidates).map((c) => c.submap);
    if (tries.length > 0) {
      const dist = this.distances.compute(trajectory.adjacency, trajectory.nodes.length, id, closureHorizon(this.P), tries);
      for (const s of tries) this.tryClosure(id, s, dist.get(s.index) ?? Infinity, trajectory, submaps);
    }
    return this.notes;
  }

  /**
   * End of run: the nodes (from `from` on) of parts not joined to segment 0's get the searches
   * the live budget left out. Live, a global search comes every GLOBAL_EVERY closure searches,
   * and what it finds waits for a second closure; a part that began near the end of the log
   * (Intel `kidnap` seed 4: put down with 40 scans to go) ends unjoined, placed where the
   * odometry, blind to the carry, put it. Here every such node tests the closures waiting for
   * it, and global searches run evenly along those parts' path (every closureEveryMetres or
   * farther, at most finalJoinSearches; 0: no pass). A join found here passes the same checks
   * as live. Returns the node to start from next time.
   */
  finalJoins(from: number, trajectory: Trajectory, submaps: SubmapManager): number {
    const { nodes } = trajectory;
    const budget = this.P.finalJoinSearches;
    if (budget === 0) return nodes.length;
    const apart = (id: number) => nodes[id]!.points.length >= 2 * MIN_CLOSURE_POINTS && !this.joins.joined(nodes[id]!.segment, 0);
    let path = 0;
    for (let id = from + 1; id < nodes.length; id++) if (apart(id) && apart(id - 1)) path += nodes[id]!.path - nodes[id - 1]!.path;
    const spacing = Math.max(this.P.closureEveryMetres, path / budget);
    const saved = this.searchesSinceGlobal;
    let searches = 0;
    let last = -Infinity;
    for (let id = from; id < nodes.length; id++) {
      if (!apart(id)) continue;
      const node = nodes[id]!;
      for (const c of this.far.toConfirm(id, node.segment, node.path, nodes, trajectory.graph.poses)) {
        this.tryClosure(id, c.submap, Infinity, trajectory, submaps, { predicted: c.predicted, window: CONFIRM_WINDOW });
      }
      if (!apart(id) || searches >= budget || node.path - last < spacing) continue;
      last = node.path;
      searches++;
      this.searchesSinceGlobal = GLOBAL_EVERY;
      this.globalSearch(id, trajectory, submaps);
    }
    this.searchesSinceGlobal = saved;
    return nodes.length;
  }

  /** The optimiser dropped `n` loop edges that still disagreed, and has taken the pending ones into account. */
  optimized(dropped: number): void {
    this.accepted -= dropped;
    this.rejected += dropped;
    this.stats.residual += dropped;
    this.pending = 0;
  }

  /**
   * Every GLOBAL_EVERY closure searches, the segments this node's is not joined to, around the
   * node whose view (place-key.ts) is most like this node's scan.
   */
  private globalSearch(id: number, trajectory: Trajectory, submaps: SubmapManager): void {
    const segment = trajectory.nodes[id]!.segment;
    if (++this.searchesSinceGlobal < GLOBAL_EVERY) return;
    const others = submaps.all.filter((s) => s.finished && s.frozen!.width > 0 && !this.joins.joined(s.segment, segment));
    if (others.length === 0) return;
    this.searchesSinceGlobal = 0;
    const alike = this.alikePlace(trajectory.nodes[id]!.points, others, trajectory);
    if (!alike) return;
    const placed = { predicted: alike.predicted, window: { linear: this.P.closureWindowMax, angular: Math.PI }, minHitShare: GLOBAL_MIN_HIT_SHARE };
    this.tryClosure(id, alike.submap, Infinity, trajectory, submaps, placed);
  }

  /**
   * Among the nodes of `among` (finished submaps), the one whose view is most like the scan
   * `points` (robot frame): its submap, and where it was in that submap's frame.
   */
  alikePlace(points: Float64Array, among: readonly Submap[], trajectory: Trajectory): { submap: Submap; predicted: Pose2 } | null {
    const { nodes, graph } = trajectory;
    const profile = scanProfile(points);
    const alike = mostAlike(among, (s, n) => viewDistance(profile, this.view(s, n, nodes)).cost);
    if (!alike) return null;
    const { submap: s, node: n } = alike;
    return { submap: s, predicted: compose(nodes[s.anchorNode]!.local, between(graph.poses[s.anchorNode]!, graph.poses[n]!)) };
  }

  /** The view from node `n`'s place in submap `s` (where its scan went in), cast when first asked. */
  private view(s: Submap, n: number, nodes: readonly TrajectoryNode[]): Float32Array {
    const k = `${s.index}:${n}`;
    let v = this.views.get(k);
    if (!v) this.views.set(k, (v = viewProfile(s.frozen!, nodes[n]!.local.x, nodes[n]!.local.y)));
    return v;
  }

  /**
   * One candidate: `placed` searches where it says (a waiting closure's place, a global search's),
   * not where the graph does. True when the match verified (added, or waiting for a second).
   */
  private tryClosure(id: number, s: Submap, graphDistance: number, trajectory: Trajectory, submaps: SubmapManager, placed?: Placed): boolean {
    const P = this.P;
    const node = trajectory.nodes[id]!;
    const anchor = trajectory.nodes[s.anchorNode]!;
    const poses = trajectory.graph.poses;
    // Where the graph believes the node is, in the submap's frame.
    const predicted = placed?.predicted ?? compose(anchor.local, between(poses[s.anchorNode]!, poses[id]!));
    const across = !this.joins.joined(anchor.segment, node.segment);
    const window = placed?.window ?? partWindow(graphDistance, anchor.segment, node.segment, this.joins, P);
    const matcher = submaps.matcher(s);
    this.stats.tried++;
    if (window.angular >= Math.PI) this.stats.anyHeading++;
    // Across parts no closure has joined, a rival must also match (loop-closure.ts, hasRival):
    // such a closure acts only once a second agrees and the parts' maps agree at the join, and a
    // flank of the right peak taken for a rival kept segments apart (Intel `kidnap` seed 1,
    // revisits 0.81 → 0.31 m). Within a part a closure acts at once: the score alone decides
    // (as the only rule everywhere, Intel `kidnap` seed 1 went to 11.9 m).
    const strict = placed?.minHitShare === undefined ? P : { ...P, closureMinHitShare: Math.max(P.closureMinHitShare, placed.minHitShare) };
    const checks = across && P.rivalAcrossParts === 'match' ? { ...strict, closureRivalMustMatch: true } : strict;
    const verdict = verifyClosure(matcher, node.points, predicted, window, checks);
    if (!verdict.accepted) {
      if (verdict.reason !== 'no-match') this.rejected++;
      this.stats[verdict.reason]++;
      return false;
    }
    const edge = {
      from: s.anchorNode,
      to: id,
      z: between(anchor.local, verdict.pose),
      infoXY: 1 / (P.loopSigmaXY * P.loopSigmaXY),
      infoTheta: 1 / (P.loopSigmaTheta * P.loopSigmaTheta),
      huber: P.huberDelta,
    };
    // Beyond the graph-distance horizon, or across segments no path joins (the window at its
    // caps), one verified match is not enough: it waits for a second that agrees (FarClosures),
    // which later nodes look for where this one puts them.
    if (!Number.isFinite(graphDistance)) {
      const pair = anchor.segment === node.segment ? `${node.segment}` : `${anchor.segment}-${node.segment}`;
      const first = this.far.offer(edge, pair, poses, node.path, s);
      if (!first) return true;
      const agreement = across ? this.partsAgreement(edge, trajectory, submaps) : null;
      if (agreement && mapsDisagree(agreement)) {
        // Both matches put the node at a lookalike: the parts' maps say so (see map-agreement.ts).
        this.rejected++;
        this.stats['maps-disagree']++;
        const share = (100 * agreement.conflict) / (agreement.agree + agreement.conflict);
        this.notes.push(`map segments ${anchor.segment} and ${node.segment} look alike here, but their maps disagree (${share.toFixed(0)} % of the walls compared stand on the other's free floor): not joined`);
        return false;
      }
      this.add(first, trajectory);
    }
    this.add(edge, trajectory);
    s.lastClosurePath = node.path;
    return true;
  }

  /**
   * How the two parts joining `edge` would bring together agree where both have seen: the
   * node's part moved as the join would move it, against the anchor's, near the join's place.
   */
  private partsAgreement(edge: LoopEdge, trajectory: Trajectory, submaps: SubmapManager): MapAgreement {
    const poses = trajectory.graph.poses;
    const move = compose(compose(poses[edge.from]!, edge.z), inverse(poses[edge.to]!));
    const part = (node: number, moved: boolean): PlacedMap[] => {
      const root = this.joins.rootOf(trajectory.nodes[node]!.segment);
      const out: PlacedMap[] = [];
      for (const s of submaps.all) {
        if (this.joins.rootOf(s.segment) !== root) continue;
        const { grid, frozen } = s;
        const toMap = trajectory.submapToMap(s);
        const toCommon = moved ? compose(move, toMap) : toMap;
        if (grid) out.push({ extent: grid, toCommon, cells: () => cellMapOf(matchFields(grid).fine) });
        else if (frozen && frozen.width > 0) out.push({ extent: frozen, toCommon, cells: () => cellMapOfFrozen(frozen) });
      }
      return out;
    };
    // The join's place: the node where the edge puts it, in the anchor's part's frame.
    const at = compose(poses[edge.from]!, edge.z);
    return agreementAt(part(edge.from, false), part(edge.to, true), at);
  }

  private add(edge: LoopEdge, trajectory: Trajectory): void {
    const a = trajectory.nodes[edge.from]!.segment, b = trajectory.nodes[edge.to]!.segment;
    if (!this.joins.joined(a, b)) {
      // The part not holding the gauge (the larger root) moves onto the other.
      const ra = this.joins.rootOf(a), rb = this.joins.rootOf(b);
      const moved = Math.max(ra, rb);
      alignJoinedPart(edge, trajectory, (seg) => this.joins.rootOf(seg) === moved);
    }
    trajectory.addLoopEdge(edge);
    this.joins.join(a, b);
    this.pending++;
    this.accepted++;
  }
}
