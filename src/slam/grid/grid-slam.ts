/**
 * GridSlam: occupancy-grid SLAM with submaps and loop closure, after Cartographer
 * (Hess et al. 2016) with Hector-style refinement (Kohlbrecher et al. 2011).
 *
 * Per scan (real time), in stages:
 *  - predict (predict.ts): from odometry, or at constant velocity without it; jumps detected;
 *  - match (match.ts): the scan against the older active submap, from the prediction; a scan
 *    that matches badly is rejected (neither inserted nor trusted);
 *  - insert (trajectory.ts, submaps.ts): after enough motion, a pose-graph node whose scan
 *    goes into the two active submaps.
 * Every few nodes (budgeted):
 *  - close loops (closures.ts): the newest node against finished submaps near it, verified;
 *  - optimise (optimize.ts): the SE(2) pose graph, dropping loop edges that still disagree.
 * The map is the submaps drawn at their optimised poses. Every update ends in finishUpdate.
 *
 * No DOM, no Node APIs: the same code runs in Node and in a Web Worker.
 */
import type { SlamEngine, SlamMap, SlamUpdate } from '../../core/contracts.js';
import { between, compose, inverse, type Pose2 } from '../../core/pose.js';
import type { Segment } from '../../core/segment.js';
import type { OccupancyGrid, Odometry, Scan } from '../../core/types.js';
import { LoopCloser, type ClosureStats } from './closures.js';
import { MapRenderer, type PlacedSubmap } from './map-render.js';
import { CLOSURE_POINTS, judgeMatch, LostDetector, matchScan, type MatchResult } from './match.js';
import { odometryResidual } from './map-opinion.js';
import { OptimizeSchedule, optimizeAndPrune } from './optimize.js';
import { resolveGridSlamParams, type GridSlamParams } from './params.js';
import type { PoseEdge } from './pose-graph.js';
import { MotionPredictor, type OdometryStep } from './predict.js';
import { measuredStep } from '../odometry-guard.js';
import { prepareScan, subsample } from './scan-points.js';
import { SubmapManager } from './submaps.js';
import { nodeDue, Trajectory, type StepDoubt } from './trajectory.js';
import { placeKeptScans } from './place-kept.js';
import { adoptFailing, MAX_ORPHAN_GROUPS, placeOrphans, type OrphanGroup } from './orphans.js';
import { startRecord, type UpdateRecord } from './update-info.js';

export type { GridSlamInfo } from './update-info.js';

/** Fewer valid returns than this and a scan is neither matched nor inserted (nor a failure). */
const MIN_SCAN_RETURNS = 10;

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

/** Scans were lost, and the odometry did not measure the motion across the gap (frozen, or a guess): picked up? */
function mayBeCarried(step: OdometryStep): boolean {
  return step.gap && (step.frozen || step.estimatedPose);
}

export class GridSlam implements SlamEngine {
  readonly name = 'grid';
  readonly params: GridSlamParams;
  readonly map: SlamMap;
  mapVersion = 0;

  private readonly renderer: MapRenderer;
  /** Nodes, scans and the pose graph. */
  private readonly traj: Trajectory;
  private readonly submaps: SubmapManager;
  private readonly predictor: MotionPredictor;
  private readonly health = new LostDetector();
  private readonly closures: LoopCloser;
  private readonly optimizeSchedule: OptimizeSchedule;
  /** The tracked pose in the local (scan-matching) frame, and the path length along it [m]. */
  private local: Pose2 = { x: 0, y: 0, theta: 0 };
  private pathLength = 0;
  /** The last scan's ranges, to recognise a repeated revolution. */
  private lastRanges: Float32Array | null = null;
  /** The last scan's points (robot frame) when it was matched and inserted, else null. */
  private previousPoints: Float64Array | null = null;
  /** Whether the last scan had odometry (a change is worth a note). */
  private hadOdometry: boolean | null = null;
  /** How the motion since the last node is known, when odometry did not confirm it (see StepDoubt). */
  private doubt: StepDoubt | null = null;
  /** The scan that began the current run of rejected scans (-1 while tracking holds), kept until a match or a new segment's first node. */
  private failingSince = -1;
  /** Scan index of the latest step that may have been a carry (−1: none yet). */
  private carriedAt = -1;

  constructor(options: Partial<GridSlamParams> | Record<string, unknown> = {}) {
    const P = resolveGridSlamParams(options as Record<string, unknown>);
    this.params = P;
    this.renderer = new MapRenderer(P.resolution);
    this.map = new GridSlamMap(this);
    this.traj = new Trajectory(P);
    this.submaps = new SubmapManager(P, (node) => this.traj.nodes[node]!.local);
    this.predictor = new MotionPredictor(P);
    this.closures = new LoopCloser(P);
    this.optimizeSchedule = new OptimizeSchedule(P);
  }

  /** Why closure candidates failed (searches without a match count as no-match). */
  get closureStats(): Readonly<ClosureStats> {
    return this.closures.stats;
  }

  // ───────────────────────────── public API ─────────────────────────────

  update(scan: Scan, odometry: Odometry): SlamUpdate {
    const t0 = performance.now();
    const P = this.params;
    const u = startRecord(scan.stamp, prepareScan(scan, P.maxRange, P.clearDistance, P.matchPoints), this.submaps.segment, t0);
    const step = this.predictor.observe(odometry, scan.stamp);
    const repeated = this.isRepeat(scan);
    u.info.mode = step.useOdom ? 'odometry' : 'scan-only';
    if (this.hadOdometry !== step.useOdom && (!step.useOdom || this.hadOdometry !== null)) {
      u.notes.push(step.useOdom ? 'odometry is back: predicting by it again' : 'no odometry (absent, not a number, or it never moved): tracking by scans alone');
    }
    this.hadOdometry = step.useOdom;
    if (step.warning) u.warnings.push(step.warning);
    if (this.traj.nodes.length === 0) {
      // The map frame starts at the robot (thesis 4.2).
      this.insertNode(u);
      u.info.corrected = true;
      u.info.score = 1;
    } else {
      this.track(u, step, repeated);
    }
    // The next scan's hypotheses answer to this one only if it was matched and put into the map.
    this.previousPoints = u.info.corrected && !repeated ? u.scan.match : null;
    return this.finishUpdate(u);
  }

  pose(): Pose2 {
    return this.traj.scanPose(this.traj.scanCount - 1);
  }

  private finalFrom = 0;
  /** Scans between two carries that never matched, for the end of the run (orphans.ts). */
  private orphans: OrphanGroup[] = [];

  trajectory(): Pose2[] {
    this.flush();
    return Array.from({ length: this.traj.scanCount }, (_, i) => this.traj.scanPose(i));
  }

  /**
   * Before the trajectory is read: a pending optimisation, then the end-of-run searches for the
   * parts not joined (closures.ts, finalJoins; each node once) and the optimisation they call
   * for, and for the scans between two carries (orphans.ts).
   */
  flush(): void {
    if (this.closures.pending > 0) this.optimize();
    this.finalFrom = this.closures.finalJoins(this.finalFrom, this.traj, this.submaps);
    if (this.closures.pending > 0) this.optimize();
    if (this.params.finalJoinSearches > 0) placeOrphans(this.orphans, this.traj, this.closures, this.submaps, this.params);
    this.orphans = [];
  }

  /** Loop-closure edges currently acting (for tests and diagnostics). */
  loopEdges(): readonly PoseEdge[] {
    return this.traj.graph.edges.filter((e) => e.kind === 'loop' && e.enabled);
  }

  /** Approximate bytes held by maps and caches. */
  memoryBytes(): number {
    let b = this.submaps.memoryBytes();
    for (const n of this.traj.nodes) b += n.points.byteLength;
    return b;
  }

  renderGrid(): OccupancyGrid {
    // Finished submaps are cached by the renderer until the pose graph moves them.
    const { finished, live } = this.placements(true);
    return this.renderer.render(finished, live);
  }

  /** The submaps at their optimised poses: finished (and frozen) ones, and the live ones if asked. */
  private placements(withLive: boolean): { finished: PlacedSubmap[]; live: PlacedSubmap[] } {
    const finished: PlacedSubmap[] = [];
    const live: PlacedSubmap[] = [];
    for (const s of this.submaps.all) {
      if (s.nodes.length === 0) continue;
      if (s.finished && s.frozen) finished.push({ grid: s.bytes(), toMap: this.traj.submapToMap(s) });
      else if (withLive) live.push({ grid: s.bytes(), toMap: this.traj.submapToMap(s) });
    }
    return { finished, live };
  }

  // ───────────────────────────── the stages ─────────────────────────────

  /** Every scan after the first: predict, then keep the prediction, start a segment, or match. */
  private track(u: UpdateRecord, step: OdometryStep, repeated: boolean): void {
    const prediction = this.predictor.predict(this.local, step);
    u.info.odometryScale = prediction.scale;
    u.info.odometryTurnScale = prediction.turnScale;
    const hypotheses = this.predictor.hypotheses(this.local, step);
    // Where the robot most likely is when the scan cannot say.
    const likely = hypotheses[0]?.pose ?? prediction.pose;
    const kept = hypotheses[0]?.kind ?? 'prediction';
    const target = this.submaps.matchTarget;
    if (step.frozen && step.gap) {
      // No scans for a while, and the odometry did not move although the robot had been: carried?
      // The scans still track, but the step is kept loose so a later loop closure can move it.
      this.noteDoubt('relocalised', null);
      u.warnings.push(`odometry did not move across a gap of ${step.dt.toFixed(1)} s while the robot had been moving (picked up?): this step is held loosely`);
    }
    if (u.scan.match.length < 2 * MIN_SCAN_RETURNS) {
      // Too few returns to say anything (open space, sensor blinded): keep the prediction.
      this.advance(likely);
      this.predictor.untrusted();
      u.notes.push(`only ${u.scan.match.length / 2} returns: scan not matched nor inserted, kept ${kept}`);
    } else if (repeated) {
      // A laser driver re-sent the last revolution: its ranges say nothing about this moment.
      this.advance(likely);
      this.predictor.untrusted();
      u.notes.push(`repeated scan (same ranges as the last one): not matched nor inserted, kept ${kept}`);
    } else if (!target) {
      // A fresh segment (after being lost for good) starts from this scan.
      this.advance(likely);
      this.predictor.untrusted();
      const id = this.insertNode(u);
      // The scans kept before it stay on the odometry: the new segment's map is too young to place them.
      const run = { failingSince: this.failingSince, carriedAt: this.carriedAt, carried: mayBeCarried(step) };
      const orphans = adoptFailing(this.traj, id, run, this.traj.takeUnplaced(), CLOSURE_POINTS);
      if (orphans) this.orphans = [...this.orphans, orphans].slice(-MAX_ORPHAN_GROUPS);
      this.failingSince = -1;
      u.notes.push(`first scan of map segment ${this.submaps.segment}`);
    } else {
      const tm = performance.now();
      u.tried = true;
      if (mayBeCarried(step)) this.carriedAt = this.traj.scanCount;
      const carried = mayBeCarried(step) || this.health.carried;
      const previous = this.previousPoints ? { pose: this.local, points: this.previousPoints } : undefined;
      const outcome = matchScan(target, u.scan.match, { hypotheses, local: this.local, lost: this.health.lost, implausible: step.jumped, carried, unmeasured: step.frozen && step.unmeasured, afterRejected: this.health.failures > 0, previous }, this.params);
      u.info.matchMs = performance.now() - tm;
      if (outcome.note) u.notes.push(outcome.note);
      this.judge(u, step, { likely, chained: prediction.pose }, kept, outcome.result, outcome.quick);
    }
  }

  /** Accepts or rejects the match (`likely`: where the robot most likely is; `chained`: where the odometry alone puts it). */
  private judge(u: UpdateRecord, step: OdometryStep, { likely, chained }: { likely: Pose2; chained: Pose2 }, kept: string, result: MatchResult | null, quick: boolean): void {
    const P = this.params;
    u.info.quick = quick;
    u.info.score = result ? result.score : 0;
    u.info.overlap = result ? result.overlap : 0;
    u.info.hypothesis = result?.from ?? 'none';
    const { accepted, littleOverlap } = judgeMatch(result, P, this.health.failures > 0);
    if (littleOverlap) u.notes.push(`little overlap with the map (${(result!.overlap * 100).toFixed(0)} % of points): trusting the prediction more`);
    if (result?.from === 'wide-search') {
      // One scan is not enough to jump elsewhere in the map: kept out, the next scan confirms or not.
      this.predictor.relocalised(result.pose, step);
      u.found = result.pose;
      this.reject(u, step, likely, kept, null);
    } else if (accepted) this.accept(u, step, result!, littleOverlap, { likely, chained });
    else this.reject(u, step, likely, kept, result);
  }

  /** A bad match is not written into the map: keep the most likely hypothesis; lost after a few in a row. */
  private reject(u: UpdateRecord, step: OdometryStep, likely: Pose2, kept: string, result: MatchResult | null): void {
    const P = this.params;
    u.info.corrected = false;
    u.notes.push(result ? `match score ${result.score.toFixed(2)} < ${P.minMatchScore}: scan not inserted, kept ${kept}` : 'no match found: scan not inserted');
    this.noteDoubt('scan-only', null);
    if (this.failingSince < 0) this.failingSince = this.traj.scanCount;
    this.advance(likely);
    this.predictor.untrusted();
    if (mayBeCarried(step)) this.health.carryRejected();
    const state = this.health.rejected(step.jumped, P.lostAfter);
    if (state === 'lost') u.warnings.push(`lost: ${this.health.failures} scan(s) did not match; searching a wider window`);
    else if (state === 'new-segment') {
      // Relocalising kept failing: a new, disconnected segment with fresh submaps.
      this.submaps.startSegment();
      this.health.matched();
      u.warnings.push(`could not re-localise: started map segment ${this.submaps.segment} (old map kept unchanged)`);
    }
  }

  /** A good match: trust it, learn the odometry's error and calibration from it, and make a node when moved enough. */
  private accept(u: UpdateRecord, step: OdometryStep, result: MatchResult, littleOverlap: boolean, { likely, chained }: { likely: Pose2; chained: Pose2 }): void {
    const P = this.params;
    // Confirmed somewhere else: the scans kept out since the engine began to fail (since the
    // carry, if one came after that) followed the odometry's chain from the wrong place; they
    // move with the jump, and then with this node.
    const movedFrom = result.from !== 'relocalised' || this.failingSince < 0 ? -1 : Math.max(this.failingSince, this.carriedAt);
    this.health.matched();
    this.failingSince = -1;
    u.info.corrected = true;
    const confident = !littleOverlap && result.score >= P.quickMatchScore && result.from === 'odometry';
    // Calibration learns from confident matches of plain odometry steps only.
    if (measuredStep(step) && confident) this.predictor.calibrate(this.local, result.pose, step.delta!);
    let odometryError = null;
    const target = this.submaps.matchTarget;
    if (confident && step.delta && !step.jumped && !step.frozen && target?.grid) {
      odometryError = odometryResidual(target.grid, u.scan.match, result.pose, compose(this.local, step.delta), P);
    }
    this.predictor.trusted(this.local, result.pose, step, odometryError, result.from);
    // The scans kept on predictions since the last match share the chain's error (trajectory.ts).
    if (movedFrom < 0 && result.from !== 'relocalised') this.traj.bridgeKept(likely, result.pose, u.stamp);
    if (result.from === 'relocalised') this.noteDoubt('relocalised', result.information ?? null);
    else if (result.from !== 'odometry' || step.jumped || step.frozen) this.noteDoubt('scan-only', result.information ?? null);
    else if (this.doubt && result.information) this.doubt.information = result.information;
    this.advance(result.pose);
    if (!nodeDue(this.traj.lastNode!, this.local, u.stamp, P)) return;
    const id = this.insertNode(u);
    if (movedFrom >= 0) this.traj.rereference(movedFrom, id, compose(result.pose, inverse(chained)));
    const tc = performance.now();
    this.optimizeSchedule.nodeAdded();
    if (this.closures.schedule.nodeAdded(this.pathLength)) u.notes.push(...this.closures.search(id, this.traj, this.submaps));
    u.info.closureMs = performance.now() - tc;
    if (this.optimizeSchedule.due(this.closures.pending, this.pathLength)) {
      const to = performance.now();
      this.optimize();
      u.info.optimizeMs = performance.now() - to;
    }
  }

  /** The insert stage: a node at the tracked pose, its scan into the active submaps. */
  private insertNode(u: UpdateRecord): number {
    const ti = performance.now();
    const node = { local: this.local, stamp: u.stamp, path: this.pathLength, segment: this.submaps.segment };
    const id = this.traj.addNode({ ...node, points: subsample(u.scan.match, CLOSURE_POINTS).slice() }, this.doubt);
    this.doubt = null;
    this.traj.nodes[id]!.submaps = this.submaps.insert(id, this.local, u.scan, this.pathLength);
    this.mapVersion++;
    u.info.insertMs = performance.now() - ti;
    u.info.nodeAdded = true;
    return id;
  }

  /** The optimise stage, and its bookkeeping: counts, schedule, map version. */
  private optimize(): void {
    this.closures.optimized(optimizeAndPrune(this.traj.graph, this.params));
    this.optimizeSchedule.done(this.pathLength);
    this.mapVersion++;
  }

  /** The motion since the last node is less sure than an odometry-confirmed match: its edge will say so. */
  private noteDoubt(kind: StepDoubt['kind'], information: Float64Array | null): void {
    const worse = !this.doubt || (kind === 'relocalised' && this.doubt.kind !== 'relocalised');
    if (worse) this.doubt = { kind, information };
    else if (information) this.doubt!.information = information;
  }

  /** Moves the tracked pose. */
  private advance(p: Pose2): void {
    const d = between(this.local, p);
    this.pathLength += Math.hypot(d.x, d.y);
    this.local = p;
  }

  /** The scan repeats the previous one's ranges exactly (a laser driver re-sending a revolution). */
  private isRepeat(scan: Scan): boolean {
    const last = this.lastRanges;
    const r = scan.ranges;
    let same = last !== null && last.length === r.length;
    for (let i = 0; same && i < r.length; i++) {
      const a = r[i]!, b = last![i]!;
      if (a !== b && !(Number.isNaN(a) && Number.isNaN(b))) same = false;
    }
    if (!same) this.lastRanges = r.slice();
    return same;
  }

  /** The one end of every update: the scan's pose, the stamp for the next dt, the info. */
  private finishUpdate(u: UpdateRecord): SlamUpdate {
    // A scan the matcher was tried on and kept out is remembered for the map to place later.
    if (!u.info.nodeAdded) this.traj.recordScan(this.local, u.stamp, u.info.corrected, u.tried && !u.info.corrected ? { points: u.scan.match, found: u.found } : undefined);
    if (u.info.corrected && (u.info.score ?? 0) >= this.params.quickMatchScore) placeKeptScans(this.traj, this.submaps.matchTarget, this.params, { pose: this.local, points: u.scan.match });
    this.predictor.endScan(u.stamp);
    const info = u.info;
    if (u.notes.length) info.note = u.notes.join('; ');
    if (u.warnings.length) info.warning = u.warnings.join('; ');
    info.nodes = this.traj.nodes.length;
    info.submaps = this.submaps.all.length;
    info.loopClosures = this.closures.accepted;
    info.rejectedClosures = this.closures.rejected;
    info.segment = this.submaps.segment;
    info.odometryError = { translation: this.predictor.error.rateT, rotation: this.predictor.error.rateR };
    // Where finished submaps are drawn is settled here, every update, so the grid of an update
    // does not depend on which earlier grids were asked for (MapRenderer.commit).
    this.renderer.commit(this.placements(false).finished);
    info.elapsedMs = performance.now() - u.t0;
    return { pose: this.pose(), map: this.map, info };
  }
}
