import { between, compose, IDENTITY_POSE, type Pose2 } from '../../core/pose.js';
import type { SlamEngine } from '../../core/contracts.js';
import type { Odometry, Scan } from '../../core/types.js';
import { readCarmenEntries } from '../../io/carmen/reader.js';
import { laserRecordToScan } from '../../io/carmen/scan.js';
import { MAX_APP_LOG_READINGS } from '../../core/limits.js';
import type { CarmenError } from '../../io/carmen/types.js';
import { MAX_TRUEPOS_GAP_S } from '../../io/carmen/trajectory.js';
import { makeSlam } from './factories.js';
import { FrameBuilder } from './frame-builder.js';
import type { FromWorker, Metrics, RunSettings } from './protocol.js';
import { mcapFileName, recordingFullMessage, SessionRecorder, type Recording } from './session-recorder.js';
import { yieldTask } from './yield-task.js';

/** Bytes handed to the reader at a time: small enough for a smooth progress bar. */
const CHUNK_BYTES = 64 * 1024;
/** Progress and live frames at most this often [ms]. */
const PROGRESS_PERIOD_MS = 100;


/**
 * A CARMEN log through SLAM, in the worker: read (gzip or not) with progress, run the chosen
 * engine over every front-laser scan with progress and a live map, then serve seeks along the
 * timeline. The log's laser poses are the odometry (like `rumbo slam`); TRUEPOS, when present,
 * is only used for the error metrics.
 */
export class ReplaySession {
  private scans: Scan[] = [];
  private odoms: Odometry[] = [];
  private truths: (Pose2 | undefined)[] = [];
  private est: Pose2[] = [];
  private slamMs: number[] = [];
  private slam: SlamEngine | null = null;
  private readonly frames = new FrameBuilder();
  /** The SLAM pass, step by step, for the MCAP export. */
  private readonly recorder = new SessionRecorder();
  private ready = false;
  cancelled = false;

  constructor(
    private readonly name: string,
    private readonly settings: RunSettings,
    private readonly post: (m: FromWorker, transfer?: Transferable[]) => void,
  ) {}

  async open(bytes: Uint8Array): Promise<void> {
    const total = bytes.length;
    let consumed = 0;
    let lastProgress = 0;
    const progress = async (phase: 'load' | 'slam', fraction: number, detail: string, force = false): Promise<void> => {
      const now = performance.now();
      if (!force && now - lastProgress < PROGRESS_PERIOD_MS) return;
      lastProgress = now;
      this.post({ type: 'progress', phase, fraction, detail });
      await yieldTask();
    };
    function* chunks(): Generator<Uint8Array> {
      for (let i = 0; i < total; i += CHUNK_BYTES) {
        consumed = Math.min(total, i + CHUNK_BYTES);
        yield bytes.subarray(i, consumed);
      }
    }
    const errors: CarmenError[] = [];
    let readings = 0;
    await progress('load', 0, '', true);
    for await (const { record } of readCarmenEntries(chunks(), { onError: (e) => errors.push(e) })) {
      if (this.cancelled) return;
      if (record.type === 'TRUEPOS') {
        // A scan's TRUEPOS follows it with its stamp (`rumbo log corrupt`, `rumbo sim --log`).
        const k = this.scans.length - 1;
        if (k >= 0 && this.truths[k] === undefined && Math.abs(record.stamp - this.scans[k]!.stamp) <= MAX_TRUEPOS_GAP_S) this.truths[k] = record.truePose;
      } else if (record.type === 'FLASER' || record.type === 'ROBOTLASER1') {
        const { scan, odometry } = laserRecordToScan(record);
        // Every scan is kept for the timeline: the total is bounded, not the file.
        readings += scan.ranges.length;
        if (readings > MAX_APP_LOG_READINGS) throw new Error(`the log holds more than ${MAX_APP_LOG_READINGS} laser readings, more than the app keeps for its timeline; run it with 'rumbo slam'`);
        this.scans.push(scan);
        this.odoms.push(odometry);
        this.truths.push(undefined);
      }
      await progress('load', consumed / Math.max(1, total), `${this.scans.length} scans`);
    }
    const where = (e: CarmenError): string => `line ${e.line}${e.field ? `, ${e.field}` : ''}: ${e.message}`;
    if (this.scans.length === 0) {
      throw new Error(
        errors.length > 0
          ? `no laser scans could be read (${errors.length} bad lines; first at ${where(errors[0]!)})`
          : 'no laser scans in this file (expected FLASER or ROBOTLASER1 lines of a CARMEN log)',
      );
    }
    if (errors.length > 0) {
      this.post({ type: 'notice', level: 'warn', message: `${this.name}: skipped ${errors.length} unreadable line${errors.length > 1 ? 's' : ''} (first at ${where(errors[0]!)})` });
    }
    await progress('load', 1, `${this.scans.length} scans`, true);

    const slam = makeSlam(this.settings.slam);
    this.slam = slam;
    const n = this.scans.length;
    for (let i = 0; i < n; i++) {
      if (this.cancelled) return;
      let u;
      try {
        u = slam.update(this.scans[i]!, this.odoms[i]!);
      } catch (e) {
        throw new Error(`${slam.name} SLAM failed on scan ${i + 1}: ${(e as Error).message}`, { cause: e });
      }
      this.est.push({ ...u.pose });
      this.slamMs.push(u.info.elapsedMs);
      this.record(i, slam);
      const now = performance.now();
      if (now - lastProgress >= PROGRESS_PERIOD_MS) {
        this.postFrame(i, false);
        await progress('slam', (i + 1) / n, `scan ${i + 1} of ${n}`, true);
      }
    }
    // Engines with loop closure return the optimised trajectory: show that.
    const opt = slam.trajectory();
    if (opt.length === n) this.est = opt.map((p) => ({ ...p }));
    this.ready = true;
    await progress('slam', 1, `${n} scans`, true);
    const duration = this.scans[n - 1]!.stamp - this.scans[0]!.stamp;
    this.post({ type: 'replay-ready', name: this.name, scans: n, duration });
    this.postFrame(n - 1, true);
  }

  /** The scan's step for the MCAP: live estimate, the log's odometry, truth anchored on the first estimate (like `rumbo slam --mcap`). */
  private record(i: number, slam: SlamEngine): void {
    const t = this.truths[i];
    const t0 = this.truths[0];
    const truth = t && t0 ? compose(this.est[0]!, between(t0, t)) : undefined;
    const r = this.recorder.add({ stamp: this.scans[i]!.stamp, scan: this.scans[i]!, odometry: this.odoms[i]!.pose, pose: this.est[i]!, ...(truth ? { truth } : {}) }, slam.map);
    if (r === 'filled') this.post({ type: 'notice', level: 'warn', message: `${this.name}: ${recordingFullMessage(this.recorder.summary())}` });
  }

  /** What the MCAP export needs: the SLAM pass so far (all of it once the log is ready). */
  recording(): Recording {
    return {
      recorder: this.recorder,
      map: this.slam?.map ?? null,
      name: mcapFileName({ kind: 'replay', log: this.name }),
      metadata: { source: this.name, mode: 'replay', slam: this.settings.slam },
    };
  }

  seek(index: number): void {
    if (!this.ready) return;
    this.postFrame(Math.max(0, Math.min(this.est.length - 1, Math.floor(index))), true);
  }

  /** The frame at scan `index`: the trajectory so far, that scan, the (latest) map. */
  private postFrame(index: number, force: boolean): void {
    const est0 = this.est[0] ?? IDENTITY_POSE;
    const odom0 = this.odoms[0]!.pose;
    const truth0 = this.truths[0];
    // Odometry and truth drawn in the engine's map frame, anchored at its first pose.
    const inMap = (p0: Pose2, p: Pose2): Pose2 => compose(est0, between(p0, p));
    this.frames.resetTrack();
    let ms = 0;
    for (let i = 0; i <= index && i < this.est.length; i++) {
      const e = this.est[i]!;
      const t = this.truths[i];
      const tm = t && truth0 ? inMap(truth0, t) : undefined;
      const err = tm ? Math.hypot(e.x - tm.x, e.y - tm.y) : undefined;
      this.frames.add({ time: this.scans[i]!.stamp - this.scans[0]!.stamp, stamp: this.scans[i]!.stamp, est: e, odom: inMap(odom0, this.odoms[i]!.pose), poseErrorM: err });
      ms += this.slamMs[i]!;
    }
    const k = Math.min(index, this.est.length - 1);
    const scan = this.scans[k]!;
    const metrics: Metrics = {
      time: scan.stamp - this.scans[0]!.stamp,
      scans: k + 1,
      collisions: 0,
      slamMs: this.slamMs[k] ?? 0,
      slamMeanMs: ms / Math.max(1, k + 1),
      pathLengthM: pathLength(this.est, k),
    };
    const ate = this.frames.ateM;
    if (ate !== undefined) metrics.ateM = ate;
    const { msg, transfer } = this.frames.build(
      { mode: 'replay', running: false, estPose: this.est[k]!, odomPose: inMap(odom0, this.odoms[k]!.pose), scan },
      this.slam,
      metrics,
      { kind: 'running' },
      force,
    );
    this.post(msg, transfer);
  }
}

function pathLength(p: Pose2[], upto: number): number {
  let d = 0;
  for (let i = 1; i <= upto && i < p.length; i++) d += Math.hypot(p[i]!.x - p[i - 1]!.x, p[i]!.y - p[i - 1]!.y);
  return d;
}
