/**
 * GridSlam: occupancy-grid SLAM with submaps and loop closure, after Cartographer
 * (Hess et al. 2016) with Hector-style refinement (Kohlbrecher et al. 2011).
 *
 * Per scan (real time): predict from odometry (or constant velocity without it), coarse
 * correlative search over a window, Gauss-Newton on the coarse then the fine grid, reject
 * the scan if it matches badly, else insert it into the two active submaps.
 * Every few nodes (budgeted): look for loop closures of the newest node against finished
 * submaps near it, verified by branch-and-bound over a window sized by the uncertainty,
 * then Gauss-Newton, a high score, a well-constrained match and no second peak; then
 * optimise the SE(2) pose graph (Levenberg–Marquardt, Huber on loop edges) and drop loop
 * edges that still disagree. The map is the submaps drawn at their optimised poses.
 *
 * No DOM, no Node APIs: the same code runs in Node and in a Web Worker.
 */
import type { SlamEngine, SlamInfo, SlamMap, SlamUpdate } from '../../core/contracts.js';
import { between, compose, inverse, type Pose2 } from '../../core/pose.js';
import type { Segment } from '../../core/segment.js';
import type { OccupancyGrid, Odometry, Scan } from '../../core/types.js';
import { branchAndBound, Precomputation } from './branch-and-bound.js';
import { correlativeSearch } from './correlative-search.js';
import { gaussNewtonMatch } from './gauss-newton-matcher.js';
import { verifyClosure } from './loop-closure.js';
import { insertScan } from './insert-scan.js';
import { MapRenderer, type PlacedSubmap } from './map-render.js';
import type { MatchGrid } from './match-grid.js';
import { resolveGridSlamParams, type GridSlamParams } from './params.js';
import { PoseGraph, type PoseEdge } from './pose-graph.js';
import { COARSE, UNKNOWN_MATCH_PROB } from './probability-grid.js';
import { prepareScan, subsample, type PreparedScan } from './scan-points.js';
import { frozenField, Submap } from './submap.js';

/** Points used by the coarse correlative search (it only has to find the basin). */
const CORRELATIVE_POINTS = 90;
/** Points used by branch-and-bound loop search. */
const CLOSURE_POINTS = 80;
/** Submaps whose matcher caches stay in memory (LRU). */
const CACHE_SUBMAPS = 24;
/** Fewer valid returns than this and a scan is neither matched nor inserted (nor a failure). */
const MIN_MATCH_POINTS = 10;
/** Window growth of the retry after a failed match. */
const RETRY_WIDEN = 2.5;
/** Shortest time span [s] over which odometry speed is judged for jumps. */
const JUMP_MIN_DT = 0.2;
/**
 * Odometry calibration starts once its least-squares information (decayed Σ of squared odometry
 * increments) reaches this [m²], [rad²]: a few hundred ~10 cm steps or a dozen 0.7 m ones. With
 * small steps and decay 0.999 (Σ tends to 1000·d²) it needs steps ≳ 6 cm / 2° per matched scan, so
 * slow robots (the sims' 5 Hz × 0.3 m/s) keep raw odometry; 10 m or 6 rad of path instead started
 * it too early on ACES (+0.9 mm local).
 */
const CALIBRATION_MIN_METRES2 = 4;
const CALIBRATION_MIN_RADIANS2 = 1;

function clampScale(s: number, max: number): number {
  return Number.isFinite(s) ? Math.min(1 + max, Math.max(1 - max, s)) : 1;
}

/** Relocalisation after a jump or when lost: half-window [m]. */
const RELOCALIZE_LINEAR = 2;

interface MatchResult {
  pose: Pose2;
  /** Mean probability over the points on observed cells. */
  score: number;
  overlap: number;
  /** True when Gauss-Newton from the prediction sufficed (no correlative search). */
  quick?: boolean;
}

interface NodeData {
  local: Pose2;
  stamp: number;
  /** Trajectory length [m] in the local frame when the node was made. */
  path: number;
  segment: number;
  /** Points for loop closure search (robot frame). */
  points: Float64Array;
  /** Submaps this node was inserted into. */
  submaps: number[];
}

export interface GridSlamInfo extends SlamInfo {
  score: number;
  /** Fraction of matched points that fell on observed cells. */
  overlap: number;
  mode: 'odometry' | 'scan-only';
  /** The match needed no correlative search (prediction was good). */
  quick: boolean;
  nodeAdded: boolean;
  nodes: number;
  submaps: number;
  loopClosures: number;
  rejectedClosures: number;
  segment: number;
  matchMs: number;
  insertMs: number;
  closureMs: number;
  optimizeMs: number;
  /** Online odometry calibration applied to this scan's prediction: distance and turn factors (1 = none yet). */
  odometryScale: number;
  odometryTurnScale: number;
}

class GridSlamMap implements SlamMap {
  private cached: OccupancyGrid | null = null;
  private cachedVersion = -1;
  constructor(private readonly engine: GridSlam) {}
  get version(): number {
    return this.engine.mapVersion;
  }
  lines(): Segment[] {
    return [];
  }
  grid(): OccupancyGrid {
    // No flush here: planners read the map every replan, and forcing the pose graph
    // optimisation on each read would defeat its budget (optimizeEvery*). Pending closures
    // show once the budget runs it, or after trajectory() (which flushes; exports call it).
    if (!this.cached || this.cachedVersion !== this.engine.mapVersion) {
      this.cached = this.engine.renderGrid();
      this.cachedVersion = this.engine.mapVersion;
    }
    return this.cached;
  }
}

export class GridSlam implements SlamEngine {
  readonly name = 'grid';
  readonly params: GridSlamParams;
  readonly map: SlamMap;
  mapVersion = 0;

  private readonly graph = new PoseGraph();
  private renderer: MapRenderer;
  private readonly nodes: NodeData[] = [];
  private readonly submaps: Submap[] = [];
  private active: Submap[] = [];
  /** Per scan: reference node and offset from it in the local frame. */
  private readonly scanNode: number[] = [];
  private readonly scanOffset: Pose2[] = [];

  private local: Pose2 = { x: 0, y: 0, theta: 0 };
  private lastOdom: Pose2 | null = null;
  /** Online odometry calibration: Σ matched·odometry and Σ odometry² (translation, rotation), decayed. */
  private scaleNumT = 0;
  private scaleDenT = 0;
  private scaleNumR = 0;
  private scaleDenR = 0;
  private lastStamp = NaN;
  /** Local motion of the last scan per second (robot frame), for constant-velocity prediction. */
  private velocity: Pose2 = { x: 0, y: 0, theta: 0 };
  private sawOdometryMotion = false;
  private pathLength = 0;
  private segment = 0;
  private failures = 0;
  private lost = false;
  private nodesSinceSearch = 0;
  private pathAtSearch = 0;
  private pathAtOptimize = 0;
  private nodesSinceOptimize = 0;
  private pendingClosures = 0;
  private loopClosures = 0;
  private rejectedClosures = 0;
  /** Why closure candidates failed (searches without a match count as no-match). */
  readonly closureStats = { 'no-match': 0, 'low-score': 0, degenerate: 0, ambiguous: 0, residual: 0, tried: 0 };
  private readonly cacheOrder: Submap[] = [];
  private closureCursor = 0;
  private distScratch = new Float64Array(0);
  /** Graph adjacency for uncertainty (graph distance) estimates: [neighbour, edge length m]. */
  private readonly adjacency: [number, number][][] = [];

  constructor(options: Partial<GridSlamParams> | Record<string, unknown> = {}) {
    this.params = resolveGridSlamParams(options as Record<string, unknown>);
    this.renderer = new MapRenderer(this.params.resolution);
    this.map = new GridSlamMap(this);
  }

  // ───────────────────────────── public API ─────────────────────────────

  update(scan: Scan, odometry: Odometry): SlamUpdate {
    const t0 = performance.now();
    const P = this.params;
    const prep = prepareScan(scan, P.maxRange, P.clearDistance, P.matchPoints);
    const info: GridSlamInfo = {
      corrected: false,
      elapsedMs: 0,
      score: 0,
      overlap: 0,
      mode: 'odometry',
      quick: false,
      nodeAdded: false,
      nodes: 0,
      submaps: 0,
      loopClosures: 0,
      rejectedClosures: 0,
      segment: this.segment,
      matchMs: 0,
      insertMs: 0,
      closureMs: 0,
      optimizeMs: 0,
      odometryScale: 1,
      odometryTurnScale: 1,
    };
    const notes: string[] = [];
    const warnings: string[] = [];

    // ── odometry: use it, ignore it, detect jumps ──
    const odomPose = odometry && odometry.pose && isFinitePose(odometry.pose) ? odometry.pose : null;
    if (odomPose && (odomPose.x !== 0 || odomPose.y !== 0 || odomPose.theta !== 0)) this.sawOdometryMotion = true;
    const useOdom = P.odometry === 'use' ? odomPose !== null : P.odometry === 'ignore' ? false : odomPose !== null && this.sawOdometryMotion;
    info.mode = useOdom ? 'odometry' : 'scan-only';
    const dt = Number.isFinite(this.lastStamp) ? scan.stamp - this.lastStamp : 0;
    let delta: Pose2 | null = null;
    let jumped = false;
    if (useOdom && this.lastOdom && odomPose) {
      delta = between(this.lastOdom, odomPose);
      const d = Math.hypot(delta.x, delta.y);
      // Stamps of key-framed logs can be 10 ms apart for a whole step: judge speed over ≥ 0.2 s.
      const span = Math.max(dt, JUMP_MIN_DT);
      const fast = dt >= 0 && (d / span > P.jumpSpeed || Math.abs(delta.theta) / span > P.jumpAngularSpeed);
      if (d > P.jumpDistance || fast) {
        jumped = true;
        warnings.push(`odometry jump detected (${d.toFixed(2)} m, ${((delta.theta * 180) / Math.PI).toFixed(0)}° in ${dt.toFixed(2)} s): robot picked up or wheels slipped; re-localising`);
      }
    }
    if (odomPose) this.lastOdom = { ...odomPose };

    // ── first scan: the map frame starts at the robot (thesis 4.2) ──
    if (this.nodes.length === 0) {
      this.lastStamp = scan.stamp;
      const ti = performance.now();
      this.addNode(this.local, scan.stamp, prep, null);
      info.insertMs = performance.now() - ti;
      info.corrected = true;
      info.nodeAdded = true;
      info.score = 1;
      note(info, notes, warnings);
      return this.finishUpdate(info, t0);
    }

    // ── prediction ──
    let predicted: Pose2;
    // Odometry scaled by the online calibration (wheel radius → distance, wheel base → turn).
    const calMax = P.odomCalibrationMax;
    const sT = calMax > 0 && this.scaleDenT >= CALIBRATION_MIN_METRES2 ? clampScale(this.scaleNumT / this.scaleDenT, calMax) : 1;
    const sR = calMax > 0 && this.scaleDenR >= CALIBRATION_MIN_RADIANS2 ? clampScale(this.scaleNumR / this.scaleDenR, calMax) : 1;
    info.odometryScale = sT;
    info.odometryTurnScale = sR;
    if (delta && !jumped) predicted = compose(this.local, { x: delta.x * sT, y: delta.y * sT, theta: delta.theta * sR });
    else if (!useOdom && dt > 0)
      predicted = compose(this.local, { x: this.velocity.x * dt, y: this.velocity.y * dt, theta: this.velocity.theta * dt });
    else predicted = { ...this.local };

    // ── too few returns to say anything (open space, sensor blinded): keep the prediction ──
    if (prep.match.length < 2 * MIN_MATCH_POINTS) {
      this.setLocal(predicted, dt, false);
      this.recordScan();
      this.lastStamp = scan.stamp;
      notes.push(`only ${prep.match.length / 2} returns: scan not matched nor inserted, kept ${useOdom ? 'odometry' : 'prediction'}`);
      note(info, notes, warnings);
      return this.finishUpdate(info, t0);
    }

    // ── a fresh segment (after being lost) starts from this scan ──
    if (this.active.length === 0) {
      this.setLocal(predicted, dt, false);
      const ti = performance.now();
      this.addNode(this.local, scan.stamp, prep, this.nodes.length - 1);
      info.insertMs = performance.now() - ti;
      info.nodeAdded = true;
      notes.push(`first scan of map segment ${this.segment}`);
      this.lastStamp = scan.stamp;
      note(info, notes, warnings);
      return this.finishUpdate(info, t0);
    }

    // ── match against the older active submap ──
    const tm = performance.now();
    const target = this.active[0]!;
    let result: MatchResult | null = null;
    if (jumped || this.lost) {
      const centres = jumped && delta ? [compose(this.local, delta), this.local] : [predicted];
      for (const c of centres) {
        result = this.relocalize(target, prep, c);
        if (result) break;
      }
      if (result) notes.push(`re-localised in the map (score ${result.score.toFixed(2)})`);
    } else {
      const lin = useOdom ? P.searchLinear : P.searchLinearNoOdom;
      const ang = useOdom ? P.searchAngular : P.searchAngularNoOdom;
      // The odometry prior is as strong as odometry is good for this step: a few millimetres when
      // the robot barely moved (matching noise would only add jitter), weak after a long step.
      let wT = P.priorTranslationWeightNoOdom;
      let wR = P.priorRotationWeightNoOdom;
      if (useOdom && delta) {
        const motion = Math.hypot(delta.x, delta.y) + Math.abs(delta.theta);
        const sigma = P.odomPriorSigmaBase + P.odomPriorSigmaPerMetre * motion;
        const w = Math.min(P.odomPriorMaxWeight, P.odomPriorGain / (sigma * sigma));
        wT = Math.max(P.priorTranslationWeight, w);
        wR = Math.max(P.priorRotationWeight, w);
      }
      result = this.matchLocal(target, prep, predicted, lin, ang, wT, wR, useOdom);
      info.quick = result?.quick ?? false;
      if (result && result.overlap >= P.minOverlap && result.score < P.minMatchScore) {
        // Odometry can be off by more than the window (a slip): one retry over a wider one, trusting it less.
        const retry = this.matchLocal(target, prep, predicted, lin * RETRY_WIDEN, Math.min(Math.PI / 2, ang * RETRY_WIDEN), wT * 0.1, wR * 0.1, false);
        if (retry && retry.score > result.score) {
          result = retry;
          if (retry.score >= P.minMatchScore) notes.push('matched on a wider search (odometry off by more than the window)');
        }
      }
    }
    info.matchMs = performance.now() - tm;
    info.score = result ? result.score : 0;
    info.overlap = result ? result.overlap : 0;
    const littleOverlap = result !== null && result.overlap < P.minOverlap;
    if (littleOverlap) notes.push(`little overlap with the map (${(result!.overlap * 100).toFixed(0)} % of points): trusting the prediction more`);

    if (!result || (!littleOverlap && result.score < P.minMatchScore)) {
      // A bad match is not written into the map; keep the prediction.
      this.failures++;
      info.corrected = false;
      notes.push(
        result
          ? `match score ${result.score.toFixed(2)} < ${P.minMatchScore}: scan not inserted, kept ${useOdom ? 'odometry' : 'prediction'}`
          : 'no match found: scan not inserted',
      );
      this.setLocal(jumped ? this.local : predicted, dt, false);
      if (jumped || this.failures >= P.lostAfter) {
        if (!this.lost) {
          this.lost = true;
          warnings.push(`lost: ${this.failures} scan(s) did not match; searching a wider window`);
        } else if (this.failures >= 2 * P.lostAfter) {
          this.startSegment(warnings);
        }
      }
      this.recordScan();
      this.lastStamp = scan.stamp;
      note(info, notes, warnings);
      return this.finishUpdate(info, t0);
    }

    this.failures = 0;
    this.lost = false;
    info.corrected = true;
    if (delta && !jumped && !littleOverlap && result.score >= P.quickMatchScore) {
      // Calibration: least-squares scale of the matched increment over the raw odometry one,
      // from confident matches only, with a long exponential memory (a wheel's error is steady).
      const m = between(this.local, result.pose);
      const decay = P.odomCalibrationDecay;
      this.scaleNumT = decay * this.scaleNumT + m.x * delta.x + m.y * delta.y;
      this.scaleDenT = decay * this.scaleDenT + delta.x * delta.x + delta.y * delta.y;
      this.scaleNumR = decay * this.scaleNumR + m.theta * delta.theta;
      this.scaleDenR = decay * this.scaleDenR + delta.theta * delta.theta;
    }
    this.setLocal(result.pose, dt, true);

    // ── node + insertion when moved enough ──
    const last = this.nodes[this.nodes.length - 1]!;
    const rel = between(last.local, this.local);
    if (
      Math.hypot(rel.x, rel.y) >= P.nodeDistance ||
      Math.abs(rel.theta) >= P.nodeAngle ||
      scan.stamp - last.stamp >= P.nodeTime
    ) {
      const ti = performance.now();
      this.addNode(this.local, scan.stamp, prep, this.nodes.length - 1);
      info.insertMs = performance.now() - ti;
      info.nodeAdded = true;
      const tc = performance.now();
      this.nodesSinceSearch++;
      this.nodesSinceOptimize++;
      if (this.nodesSinceSearch >= P.closureEveryNodes || (this.nodesSinceSearch > 0 && this.pathLength - this.pathAtSearch >= P.closureEveryMetres)) {
        this.nodesSinceSearch = 0;
        this.pathAtSearch = this.pathLength;
        this.searchClosures(this.nodes.length - 1);
      }
      info.closureMs = performance.now() - tc;
      if (this.pendingClosures > 0 && (this.nodesSinceOptimize >= P.optimizeEveryNodes || this.pathLength - this.pathAtOptimize >= P.optimizeEveryMetres)) {
        const to = performance.now();
        this.optimize();
        info.optimizeMs = performance.now() - to;
      }
    } else {
      this.recordScan();
    }
    this.lastStamp = scan.stamp;
    note(info, notes, warnings);
    return this.finishUpdate(info, t0);
  }

  pose(): Pose2 {
    return this.globalOf(this.scanNode.length - 1);
  }

  trajectory(): Pose2[] {
    this.flush();
    const out: Pose2[] = [];
    for (let i = 0; i < this.scanNode.length; i++) out.push(this.globalOf(i));
    return out;
  }

  /** Runs a pending optimisation (called before the trajectory or map is read). */
  flush(): void {
    if (this.pendingClosures > 0) this.optimize();
  }

  /** Loop-closure edges currently acting (for tests and diagnostics). */
  loopEdges(): readonly PoseEdge[] {
    return this.graph.edges.filter((e) => e.kind === 'loop' && e.enabled);
  }

  /** Approximate bytes held by maps and caches. */
  memoryBytes(): number {
    let b = 0;
    for (const s of this.submaps) b += s.memoryBytes();
    for (const n of this.nodes) b += n.points.byteLength;
    return b;
  }

  renderGrid(): OccupancyGrid {
    // Finished submaps are cached by the renderer until the pose graph moves them.
    const finished: PlacedSubmap[] = [];
    const live: PlacedSubmap[] = [];
    for (const s of this.submaps) {
      if (s.nodes.length === 0) continue;
      (s.finished && s.frozen ? finished : live).push({ grid: s.bytes(), toMap: this.submapToMap(s) });
    }
    return this.renderer.render(finished, live);
  }

  // ───────────────────────────── internals ─────────────────────────────

  private finishUpdate(info: GridSlamInfo, t0: number): SlamUpdate {
    info.nodes = this.nodes.length;
    info.submaps = this.submaps.length;
    info.loopClosures = this.loopClosures;
    info.rejectedClosures = this.rejectedClosures;
    info.segment = this.segment;
    info.elapsedMs = performance.now() - t0;
    return { pose: this.pose(), map: this.map, info };
  }

  private setLocal(p: Pose2, dt: number, trusted: boolean): void {
    const d = between(this.local, p);
    if (trusted && dt > 0) this.velocity = { x: d.x / dt, y: d.y / dt, theta: d.theta / dt };
    else if (!trusted) this.velocity = { x: 0, y: 0, theta: 0 };
    this.pathLength += Math.hypot(d.x, d.y);
    this.local = p;
  }

  private recordScan(): void {
    const ref = this.nodes.length - 1;
    this.scanNode.push(ref);
    this.scanOffset.push(between(this.nodes[ref]!.local, this.local));
  }

  private globalOf(scanIndex: number): Pose2 {
    if (scanIndex < 0) return { x: 0, y: 0, theta: 0 };
    const n = this.scanNode[scanIndex]!;
    return compose(this.graph.poses[n]!, this.scanOffset[scanIndex]!);
  }

  /** The submap's transform local → map: its anchor node's optimised pose ⊕ inverse(local pose). */
  private submapToMap(s: Submap): Pose2 {
    const a = s.finished ? s.anchorNode : s.nodes[s.nodes.length - 1]!;
    const node = this.nodes[a]!;
    return compose(this.graph.poses[a]!, inverse(node.local));
  }

  private addNode(local: Pose2, stamp: number, prep: PreparedScan, prev: number | null): void {
    const P = this.params;
    const id = this.nodes.length;
    const global = prev === null ? { ...local } : compose(this.graph.poses[prev]!, between(this.nodes[prev]!.local, local));
    this.graph.addNode(global);
    if (prev !== null) {
      const sameSegment = this.nodes[prev]!.segment === this.segment;
      const edge = this.graph.addEdge({
        from: prev,
        to: id,
        z: between(this.nodes[prev]!.local, local),
        infoXY: sameSegment ? 1 / (P.odomSigmaXY * P.odomSigmaXY) : 1e-4,
        infoTheta: sameSegment ? 1 / (P.odomSigmaTheta * P.odomSigmaTheta) : 1e-4,
        huber: 0,
        kind: sameSegment ? 'odom' : 'weak',
      });
      this.link(edge);
    }
    const node: NodeData = {
      local: { ...local },
      stamp,
      path: this.pathLength,
      segment: this.segment,
      points: subsample(prep.match, CLOSURE_POINTS).slice(),
      submaps: [],
    };
    this.nodes.push(node);
    this.scanNode.push(id);
    this.scanOffset.push({ x: 0, y: 0, theta: 0 });

    // Submap life cycle: two overlapping active submaps; a new one starts when the newer is half full.
    const half = Math.max(1, Math.floor(P.submapScans / 2));
    const newest = this.active[this.active.length - 1];
    if (!newest || (this.active.length < 2 && (newest.insertions >= half || this.pathLength - newest.pathStart >= P.submapPathLength / 2))) {
      const s = new Submap(this.submaps.length, P.resolution, this.segment);
      s.pathStart = this.pathLength;
      s.anchorLocal = { ...local };
      s.anchorNode = id;
      this.submaps.push(s);
      this.active.push(s);
    }
    for (const s of this.active) {
      s.insertions++;
      insertScan(s.grid!, local, prep.hits, prep.clears, s.insertions, P);
      s.nodes.push(id);
      s.pathEnd = this.pathLength;
      node.submaps.push(s.index);
    }
    const oldest = this.active[0]!;
    if (this.active.length === 2 && (oldest.insertions >= P.submapScans || this.pathLength - oldest.pathStart >= P.submapPathLength)) {
      this.finishSubmap(oldest);
      this.active.shift();
    }
    this.mapVersion++;
  }

  private finishSubmap(s: Submap): void {
    s.finish();
    const mid = s.nodes[Math.floor(s.nodes.length / 2)]!;
    s.anchorNode = mid;
    s.anchorLocal = { ...this.nodes[mid]!.local };
  }

  /** Starts a new, disconnected trajectory segment with fresh submaps (the old map stays untouched). */
  private startSegment(warnings: string[]): void {
    for (const s of this.active) this.finishSubmap(s);
    this.active = [];
    this.segment++;
    this.lost = false;
    this.failures = 0;
    warnings.push(`could not re-localise: started map segment ${this.segment} (old map kept unchanged)`);
  }

  /** Coarse correlative search, then Gauss-Newton on the coarse and the fine grid. */
  private matchLocal(target: Submap | undefined, prep: PreparedScan, predicted: Pose2, lin: number, ang: number, wT: number, wR: number, quick: boolean): MatchResult | null {
    if (!target || !target.grid || prep.match.length < 6) return null;
    const P = this.params;
    const g = target.grid;
    const coarse: MatchGrid = {
      resolution: g.resolution * COARSE,
      originX: g.originX,
      originY: g.originY,
      width: g.coarseWidth,
      height: g.coarseHeight,
      values: g.coarse,
      outside: UNKNOWN_MATCH_PROB,
    };
    const fine: MatchGrid = { resolution: g.resolution, originX: g.originX, originY: g.originY, width: g.width, height: g.height, values: g.prob, outside: UNKNOWN_MATCH_PROB, seen: g.logOdds };
    const pts = prep.match;
    if (quick) {
      // Fast path: a good prediction lands in the right basin; Gauss-Newton alone confirms it.
      const gq = gaussNewtonMatch(fine, pts, predicted, predicted, wT, wR, P.gaussNewtonIterations);
      const moved = Math.hypot(gq.pose.x - predicted.x, gq.pose.y - predicted.y);
      if (gq.knownScore >= P.quickMatchScore && gq.overlap >= 0.5 && moved < P.quickMaxCorrection && Math.abs(gq.pose.theta - predicted.theta) < P.quickMaxCorrectionAngle) {
        return { pose: gq.pose, score: gq.knownScore, overlap: gq.overlap, quick: true };
      }
    }
    const few = subsample(pts, CORRELATIVE_POINTS);
    let rMax = 0;
    for (let k = 0; k < few.length; k += 2) rMax = Math.max(rMax, Math.hypot(few[k]!, few[k + 1]!));
    const angStep = Math.min((2 * Math.PI) / 180, Math.max((0.5 * Math.PI) / 180, coarse.resolution / Math.max(1, Math.min(rMax, 8))));
    const cs = correlativeSearch(coarse, few, predicted, lin, ang, 2 * g.resolution, angStep, P.correlativeTieBreak);
    // Priors pull toward the prediction: where the map is ambiguous (a corridor's axis) odometry decides.
    const gc = gaussNewtonMatch(coarse, pts, cs.pose, predicted, wT, wR, P.gaussNewtonIterations);
    const gf = gaussNewtonMatch(fine, pts, gc.pose, predicted, wT, wR, P.gaussNewtonIterations);
    return { pose: gf.pose, score: gf.knownScore, overlap: gf.overlap, quick: false };
  }

  /** Wide search (branch and bound) around `centre` in the target submap, for jumps and when lost. */
  private relocalize(target: Submap | undefined, prep: PreparedScan, centre: Pose2): MatchResult | null {
    if (!target || !target.grid || prep.match.length < 6) return null;
    const P = this.params;
    const bytes = target.bytes();
    const pc = new Precomputation(bytes);
    const pts = subsample(prep.match, CLOSURE_POINTS);
    const hit = branchAndBound(pc, pts, centre, RELOCALIZE_LINEAR, Math.PI, P.closureMinScore);
    if (!hit) return null;
    const g = target.grid;
    const fine: MatchGrid = { resolution: g.resolution, originX: g.originX, originY: g.originY, width: g.width, height: g.height, values: g.prob, outside: UNKNOWN_MATCH_PROB, seen: g.logOdds };
    const gf = gaussNewtonMatch(fine, prep.match, hit.pose, hit.pose, P.priorTranslationWeight, P.priorRotationWeight, P.gaussNewtonIterations);
    if (gf.score < P.closureMinScore) return null;
    return { pose: gf.pose, score: gf.knownScore, overlap: gf.overlap };
  }

  private cacheFor(s: Submap): NonNullable<Submap['cache']> {
    if (!s.cache) {
      const f = s.frozen!;
      s.cache = { precomp: new Precomputation(f), field: frozenField(f) };
      this.cacheOrder.push(s);
      while (this.cacheOrder.length > CACHE_SUBMAPS) {
        const old = this.cacheOrder.shift()!;
        old.cache = null;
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

  /** Loop closure search for one node against finished submaps near it. */
  private searchClosures(nodeId: number): void {
    const P = this.params;
    const node = this.nodes[nodeId]!;
    if (node.points.length < 20) return;
    const X = this.graph.poses[nodeId]!;
    const candidates: { s: Submap; d: number }[] = [];
    for (const s of this.submaps) {
      if (!s.finished || s.frozen!.width === 0) continue;
      if (node.submaps.includes(s.index)) continue;
      // Just tied to this submap: another closure a few nodes on adds little and costs a search.
      if (node.path - s.lastClosurePath < P.closureCooldown) continue;
      const T = this.submapToMap(s);
      const c = s.center();
      const cx = T.x + Math.cos(T.theta) * c.x - Math.sin(T.theta) * c.y;
      const cy = T.y + Math.sin(T.theta) * c.x + Math.cos(T.theta) * c.y;
      const d = Math.hypot(cx - X.x, cy - X.y);
      if (d <= P.closureMaxDistance) candidates.push({ s, d });
    }
    if (candidates.length === 0) return;
    candidates.sort((a, b) => a.d - b.d);
    // Nearest first, but rotate through the rest so every nearby submap gets tried over time.
    const tries: Submap[] = [candidates[0]!.s];
    for (let k = 1; k < P.closureSubmapsPerSearch && k < candidates.length; k++) {
      this.closureCursor = (this.closureCursor + 1) % (candidates.length - 1);
      const s = candidates[1 + this.closureCursor]!.s;
      if (!tries.includes(s)) tries.push(s);
    }
    // Uncertainty of the node relative to each submap grows with the graph distance between them
    // (loop edges are shortcuts): a small window right after a closure, a wide one after a long loop.
    const maxDist = Math.max(
      (P.closureWindowMax - P.closureWindowBase) / Math.max(1e-9, P.closureWindowPerMetre),
      (P.closureAngularWindow - P.closureAngularBase) / Math.max(1e-9, P.closureAngularPerMetre),
    );
    const dist = this.graphDistances(nodeId, maxDist, tries);
    for (const s of tries) this.tryClosure(nodeId, s, dist.get(s.index) ?? Infinity);
  }

  /**
   * Graph distance [m] from `source` to each submap in `targets` (to its nearest node): Dijkstra
   * over enabled edges, edge length = measured translation; stops once every target is reached
   * or beyond maxDist (unreached targets are absent from the result).
   */
  private graphDistances(source: number, maxDist: number, targets: Submap[]): Map<number, number> {
    const want = new Map<number, number[]>();
    for (const t of targets) for (const m of t.nodes) (want.get(m) ?? want.set(m, []).get(m)!).push(t.index);
    let remaining = targets.length;
    const n = this.nodes.length;
    if (this.distScratch.length < n) {
      this.distScratch = new Float64Array(Math.max(n, 2 * this.distScratch.length)).fill(Infinity);
    }
    const dist = this.distScratch;
    const touched: number[] = [source];
    dist[source] = 0;
    // Binary heap on parallel arrays (distance, node), lazy deletion.
    const hd: number[] = [0];
    const hv: number[] = [source];
    const out = new Map<number, number>();
    while (hd.length > 0) {
      const d = hd[0]!;
      const v = hv[0]!;
      const ld = hd.pop()!;
      const lv = hv.pop()!;
      if (hd.length > 0) {
        let i = 0;
        for (;;) {
          const l = 2 * i + 1;
          if (l >= hd.length) break;
          const m = l + 1 < hd.length && hd[l + 1]! < hd[l]! ? l + 1 : l;
          if (hd[m]! >= ld) break;
          hd[i] = hd[m]!;
          hv[i] = hv[m]!;
          i = m;
        }
        hd[i] = ld;
        hv[i] = lv;
      }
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
      const adj = this.adjacency[v];
      if (!adj) continue;
      for (let k = 0; k < adj.length; k++) {
        const [w, len] = adj[k]!;
        const nd = d + len;
        if (nd <= maxDist && nd < dist[w]!) {
          if (dist[w] === Infinity) touched.push(w);
          dist[w] = nd;
          let i = hd.length;
          hd.push(nd);
          hv.push(w);
          while (i > 0) {
            const p = (i - 1) >> 1;
            if (hd[p]! <= nd) break;
            hd[i] = hd[p]!;
            hv[i] = hv[p]!;
            i = p;
          }
          hd[i] = nd;
          hv[i] = w;
        }
      }
    }
    for (const t of touched) dist[t] = Infinity;
    return out;
  }

  private link(e: PoseEdge): void {
    if (e.kind === 'weak') return;
    const len = Math.hypot(e.z.x, e.z.y);
    (this.adjacency[e.from] ??= []).push([e.to, len]);
    (this.adjacency[e.to] ??= []).push([e.from, len]);
  }

  private tryClosure(nodeId: number, s: Submap, graphDistance: number): boolean {
    const P = this.params;
    const node = this.nodes[nodeId]!;
    const anchor = this.nodes[s.anchorNode]!;
    // Where the graph believes the node is, in the submap's frame.
    const predicted = compose(anchor.local, between(this.graph.poses[s.anchorNode]!, this.graph.poses[nodeId]!));
    const sameSegment = anchor.segment === node.segment;
    const travelled = graphDistance;
    const window = sameSegment && Number.isFinite(travelled) ? Math.min(P.closureWindowMax, P.closureWindowBase + P.closureWindowPerMetre * travelled) : P.closureWindowMax;
    const angWindow = sameSegment && Number.isFinite(travelled) ? Math.min(P.closureAngularWindow, P.closureAngularBase + P.closureAngularPerMetre * travelled) : P.closureAngularWindow;
    const { precomp, field } = this.cacheFor(s);
    this.closureStats.tried++;
    const verdict = verifyClosure(precomp, field, node.points, predicted, window, angWindow, P);
    if (!verdict.accepted) {
      if (verdict.reason !== 'no-match') this.rejectedClosures++;
      this.closureStats[verdict.reason]++;
      return false;
    }
    const loop = this.graph.addEdge({
      from: s.anchorNode,
      to: nodeId,
      z: between(anchor.local, verdict.pose),
      infoXY: 1 / (P.loopSigmaXY * P.loopSigmaXY),
      infoTheta: 1 / (P.loopSigmaTheta * P.loopSigmaTheta),
      huber: P.huberDelta,
      kind: 'loop',
    });
    this.link(loop);
    s.lastClosurePath = node.path;
    this.pendingClosures++;
    this.loopClosures++;
    return true;
  }

  private optimize(): void {
    const P = this.params;
    this.graph.optimize(10);
    // Consistency: loop edges that still disagree after optimisation are dropped, then re-solve.
    let dropped = 0;
    const err = new Float64Array(3);
    for (const e of this.graph.edges) {
      if (e.kind !== 'loop' || !e.enabled) continue;
      this.graph.edgeError(e, err);
      if (Math.hypot(err[0]!, err[1]!) > P.closureMaxResidual || Math.abs(err[2]!) > P.closureMaxResidualAngle) {
        e.enabled = false;
        dropped++;
      }
    }
    if (dropped > 0) {
      this.loopClosures -= dropped;
      this.rejectedClosures += dropped;
      this.closureStats.residual += dropped;
      this.graph.optimize(10);
    }
    this.pendingClosures = 0;
    this.nodesSinceOptimize = 0;
    this.pathAtOptimize = this.pathLength;
    this.mapVersion++;
  }
}

function isFinitePose(p: Pose2): boolean {
  return Number.isFinite(p.x) && Number.isFinite(p.y) && Number.isFinite(p.theta);
}

function note(info: SlamInfo, notes: string[], warnings: string[]): void {
  if (notes.length) info.note = notes.join('; ');
  if (warnings.length) info.warning = warnings.join('; ');
}
