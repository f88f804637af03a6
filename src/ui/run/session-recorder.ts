/**
 * What the app's MCAP export holds: the steps of the current run (a simulated mission, a
 * replayed log, a robot drive), recorded in the Pilot worker as they happen, with snapshots
 * of the SLAM map at the cadence the MCAP writer sends /map. Export feeds them to a fresh
 * RunMcapWriter over a TempBuffer, so an export mid-run leaves the run and its recording
 * going, and the file equals the one the writer would have written live.
 *
 * Memory: the recording stops once the file it makes would pass `maxBytes` (estimated
 * from the messages' CDR sizes); the run goes on, and the export holds the run's first part.
 */
import type { Point2 } from '../../core/pose.js';
import type { OccupancyGrid } from '../../core/types.js';
import { RunMcapWriter, TempBuffer, type GridSource, type RunMcapOptions, type RunStep } from '../../io/mcap/index.js';
import { yieldTask } from './yield-task.js';

/**
 * The largest MCAP the app records [bytes]: over half an hour of a simulated mission (~32 kB
 * per simulated second on the presets, most of it the planned path; a mission times out at
 * 600 s), a 20-minute building log with room to spare, and small enough that the worker can
 * hold the recording and the file while it writes.
 */
export const MAX_RECORDING_BYTES = 64_000_000;

/**
 * The /map cadence, given to the writer so the snapshots follow the same rule: at most once a
 * second, and at most 16 kB of map per second of run (a quarter of the CLI's default: the app
 * holds the file in memory). A 1200 × 1200 building map then goes out every 90 s, so a
 * 20-minute log (aces) is ~20 MB; the small maps of a simulated floor every few seconds.
 */
export const RECORD_GRID_PERIOD_S = 1;
export const RECORD_GRID_BYTES_PER_S = 16_000;

/** The export yields to the worker's messages every this many steps (a run may go on meanwhile). */
const YIELD_EVERY_STEPS = 500;

/**
 * Estimated bytes in the file per message, from the CDR layout of each type plus the MCAP
 * message record (31 bytes) and a share of the chunk index; within ~10 % of real files.
 */
const EST = {
  record: 40,
  scanFixed: 70,
  perBeam: 4,
  odom: 730,
  tf: 210,
  pose: 90,
  pathFixed: 40,
  perPathPose: 90,
  gridFixed: 120,
} as const;

export interface RecordingSummary {
  scans: number;
  /** Stamp of the first and last recorded scan [s]. */
  firstStamp: number;
  lastStamp: number;
  /** Map snapshots (each becomes a /map message). */
  maps: number;
  /** Estimated file size [bytes]. */
  bytes: number;
  /** The cap was reached: later steps of the run are not recorded. */
  capped: boolean;
}

interface Recorded {
  step: Omit<RunStep, 'path'>;
  /** The path packed x, y (shared with the previous step when unchanged). */
  path: Float64Array | null;
}

/** A run's recording, its live map, and what its MCAP file is called and says about itself. */
export interface Recording {
  recorder: SessionRecorder;
  map: GridSource | null;
  name: string;
  metadata: Record<string, string>;
}

export type AddResult = 'recorded' | 'filled' | 'full';

export class SessionRecorder {
  private readonly steps: Recorded[] = [];
  /** Map snapshots: taken after step `at` was added. */
  private readonly grids: { at: number; grid: OccupancyGrid }[] = [];
  private estBytes = 0;
  private lastPath: Float64Array | null = null;
  private lastGoal: string | null = null;
  private lastGridStamp = -Infinity;
  private lastGridBytes = 0;
  /** The live map's version at the last snapshot. */
  private lastGridVersion = -1;
  private capped = false;

  constructor(readonly maxBytes = MAX_RECORDING_BYTES) {}

  /**
   * Records one step; `map` is read (`grid()`, copied) only when a /map message is due.
   * 'filled': this step reached the cap and is the last one recorded; 'full': the cap was
   * reached before and the step is dropped.
   */
  add(s: RunStep, map?: GridSource): AddResult {
    if (this.capped) return 'full';
    const path = s.path && s.path.length > 0 ? this.packPath(s.path) : null;
    const n = s.scan.ranges.length;
    let bytes = 5 * EST.record + EST.scanFixed + EST.perBeam * n + EST.odom + EST.tf + EST.pose;
    if (s.truth) bytes += EST.record + EST.pose;
    if (path) bytes += EST.record + EST.pathFixed + (EST.perPathPose * path.length) / 2;
    const goal = s.goal ? `${s.goal.x},${s.goal.y}` : null;
    if (goal && goal !== this.lastGoal) bytes += EST.record + EST.pose;
    let grid: OccupancyGrid | null = null;
    const period = Math.max(RECORD_GRID_PERIOD_S, this.lastGridBytes / RECORD_GRID_BYTES_PER_S);
    if (map && s.stamp - this.lastGridStamp >= period && map.version !== this.lastGridVersion) {
      grid = copyGrid(map.grid());
      bytes += EST.record + EST.gridFixed + grid.data.length;
    }
    // The step that reaches the cap is the last one recorded, with the map as it is now, so
    // the file ends with the map of its last step.
    const filled = this.estBytes + bytes > this.maxBytes;
    if (filled && !grid && map && map.version !== this.lastGridVersion) {
      grid = copyGrid(map.grid());
      bytes += EST.record + EST.gridFixed + grid.data.length;
    }
    this.lastGoal = goal;
    const { path: _omit, ...rest } = s;
    this.steps.push({ step: { ...rest, ...(s.truth ? { truth: { ...s.truth } } : {}), pose: { ...s.pose }, odometry: { ...s.odometry } }, path });
    this.lastPath = path;
    if (grid) {
      this.grids.push({ at: this.steps.length - 1, grid });
      this.lastGridStamp = s.stamp;
      this.lastGridBytes = grid.data.length;
      this.lastGridVersion = map!.version;
    }
    this.estBytes += bytes;
    this.capped = filled;
    return filled ? 'filled' : 'recorded';
  }

  get size(): number {
    return this.steps.length;
  }

  get full(): boolean {
    return this.capped;
  }

  summary(): RecordingSummary {
    const n = this.steps.length;
    return {
      scans: n,
      firstStamp: n > 0 ? this.steps[0]!.step.stamp : 0,
      lastStamp: n > 0 ? this.steps[n - 1]!.step.stamp : 0,
      maps: this.grids.length,
      bytes: this.estBytes,
      capped: this.capped,
    };
  }

  /**
   * The recording as an MCAP file. `liveMap` (the SLAM map now) ends the file when it changed
   * since the last snapshot and the recording is not capped (a capped file ends with the map
   * of its last step). Steps added while this runs are left for the next export.
   */
  async toMcap(o: { metadata?: Record<string, string>; liveMap?: GridSource } = {}): Promise<{ bytes: Uint8Array; counts: RunMcapWriter['counts'] }> {
    const n = this.steps.length;
    const grids = this.grids.slice();
    const live = o.liveMap && !this.capped && o.liveMap.version !== this.lastGridVersion ? copyGrid(o.liveMap.grid()) : null;
    const sink = new TempBuffer();
    const opts: RunMcapOptions = { gridPeriodS: RECORD_GRID_PERIOD_S, gridBytesPerS: RECORD_GRID_BYTES_PER_S };
    if (o.metadata) opts.metadata = o.metadata;
    const w = await RunMcapWriter.create(sink, opts);
    // The writer asks for the map by version: the index of the snapshot in force.
    let g = -1;
    const snapshots: GridSource = {
      get version() {
        return g;
      },
      grid: () => grids[g]!.grid,
    };
    for (let i = 0; i < n; i++) {
      while (g + 1 < grids.length && grids[g + 1]!.at <= i) g++;
      const r = this.steps[i]!;
      const step: RunStep = r.path ? { ...r.step, path: unpackPath(r.path) } : r.step;
      void w.step(step, g >= 0 ? snapshots : undefined);
      if (i % YIELD_EVERY_STEPS === YIELD_EVERY_STEPS - 1) await yieldTask();
    }
    while (g + 1 < grids.length) g++;
    if (live) {
      grids.push({ at: n - 1, grid: live });
      g = grids.length - 1;
    }
    await w.close(g >= 0 ? snapshots : undefined);
    return { bytes: sink.get(), counts: { ...w.counts } };
  }

  /** The path packed, or the previous step's array when the path did not change. */
  private packPath(path: readonly Point2[]): Float64Array {
    const last = this.lastPath;
    if (last && last.length === 2 * path.length && path.every((p, i) => last[2 * i] === p.x && last[2 * i + 1] === p.y)) return last;
    const out = new Float64Array(2 * path.length);
    path.forEach((p, i) => {
      out[2 * i] = p.x;
      out[2 * i + 1] = p.y;
    });
    return out;
  }
}

function unpackPath(a: Float64Array): Point2[] {
  const out: Point2[] = [];
  for (let i = 0; i + 1 < a.length; i += 2) out.push({ x: a[i]!, y: a[i + 1]! });
  return out;
}

function copyGrid(g: OccupancyGrid): OccupancyGrid {
  return { resolution: g.resolution, originX: g.originX, originY: g.originY, width: g.width, height: g.height, data: g.data.slice() };
}

/** Megabytes as the user reads them. */
function mb(bytes: number): string {
  return `${(bytes / 1e6).toFixed(bytes < 10e6 ? 1 : 0)} MB`;
}

/** What the user is told when the recording reaches its cap (the run goes on). */
export function recordingFullMessage(s: RecordingSummary, maxBytes = MAX_RECORDING_BYTES): string {
  const secs = (s.lastStamp - s.firstStamp).toFixed(1);
  return `The MCAP recording reached its ${mb(maxBytes)} cap after ${s.scans} scans (${secs} s): an export holds those; the run goes on unrecorded.`;
}

/** The file name of a session's MCAP: the scene and seed of a simulation, the log's own name for a replay. */
export function mcapFileName(o: { kind: 'sim' | 'robot'; scene: string; seed: number } | { kind: 'replay'; log: string }): string {
  const slug = (s: string): string => s.toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-|-$/g, '');
  if (o.kind === 'replay') return `${slug(o.log.replace(/(\.gz)?$/i, '').replace(/\.(log|clf|txt)$/i, '')) || 'log'}.mcap`;
  const base = slug(o.scene) || 'scene';
  return o.kind === 'robot' ? `robot-${base}.mcap` : `${base}-seed${o.seed}.mcap`;
}
