/**
 * The page's side of the run, without the DOM: which scene the Pilot worker has, play and
 * pause, the speed, a log replay and its timeline, the robot link and manual driving. It
 * sends ToWorker messages and takes FromWorker ones; the panels show its state and call its
 * operations, and `host.changed()` tells them to look again.
 */
import { MAX_APP_LOG_BYTES } from '../../core/limits.js';
import type { DriveCommand } from '../../core/types.js';
import type { RobotParams } from '../../core/params.js';
import type { Scene } from '../../scene/types.js';
import { DEFAULT_SPEED, type FromWorker, type McapExport, type RunSettings, type ToWorker } from '../run/protocol.js';
import type { RunState } from '../run/run-state.js';
import { tooLarge } from './file-read.js';

/** The Pilot worker as the session uses it (PilotClient; tests record the messages). */
export interface PilotPort {
  send(m: ToWorker, transfer?: Transferable[]): void;
}

export type Level = 'info' | 'warn' | 'error';

export interface SessionHost {
  /** The scene being edited. */
  scene(): Scene;
  notify(message: string, level: Level): void;
  /** Something the panels show changed (running, speed, the replay bar, the editor lock). */
  changed(): void;
  /** The run was cleared: views and charts start over. */
  cleared(): void;
  /** The view should fit what is shown (a log's map arrived, or the scene is back). */
  fit(): void;
}

/** What the replay bar under the view shows while a log is open or being read. */
export interface ReplayBar {
  /** Shown: from opening a log until it is closed. */
  open: boolean;
  name: string;
  state?: 'loading' | 'done';
  /** Fraction of the current phase done, 0–1. */
  progress: number;
  phase?: 'load' | 'slam';
  phaseText: string;
  /** The timeline: scan index shown, last index; seekable once SLAM has run over the log. */
  index: number;
  max: number;
  seekable: boolean;
  playing: boolean;
  /** "scan i / n", written when the timeline moves (it keeps a closed log's place until the next is ready). */
  label: string;
}

/** Replay plays this many scans per second at 1× (a 5 Hz log in real time)... */
export const REPLAY_SCANS_PER_S = 5;
/** ...and at most this many at any speed (the page redraws each one). */
export const REPLAY_MAX_SCANS_PER_S = 100;
/** The replay timer's period [ms]: 20 seeks a second keep playback smooth. */
export const REPLAY_TICK_MS = 50;

/** Scans the replay advances per timer tick at `speed` (0 = as fast as possible). */
export function replayScansPerTick(speed: number): number {
  const rate = speed === 0 ? REPLAY_MAX_SCANS_PER_S : Math.min(REPLAY_MAX_SCANS_PER_S, REPLAY_SCANS_PER_S * speed);
  return Math.max(1, Math.round((rate * REPLAY_TICK_MS) / 1000));
}

export function progressText(phase: 'load' | 'slam', fraction: number, detail: string): string {
  return `${phase === 'load' ? 'Reading' : 'SLAM'} ${(fraction * 100).toFixed(0)}% ${detail}`;
}

export class Session {
  settings: RunSettings;
  /** Simulated seconds per wall second, 0 = as fast as possible. */
  speed = DEFAULT_SPEED;
  /** What the play button shows: the worker runs (or a replay plays). */
  running = false;
  /** The replay bar under the view (shown while `open`). */
  readonly bar: ReplayBar = { open: false, name: '', progress: 0, phaseText: '', index: 0, max: 0, seekable: false, playing: false, label: '' };
  /** The log being replayed (its scan count is 0 until SLAM has run over it). */
  replay: { name: string; scans: number; duration: number } | null = null;
  /** The robot being driven, by its label; null in the simulator. */
  robotLabel: string | null = null;
  private hasPlayed = false;
  /** Play and pause commands sent so far: the worker's frames say which one they follow (FrameMsg.ack). */
  private commandSeq = 0;
  private sceneDirty = true;
  private replayTimer: ReturnType<typeof setInterval> | null = null;
  private nextExportId = 1;
  private readonly pendingExports = new Map<number, (r: McapExport) => void>();

  constructor(
    private readonly run: RunState,
    private readonly pilot: PilotPort,
    private readonly host: SessionHost,
    settings: RunSettings,
  ) {
    this.settings = settings;
  }

  /** No editing while the robot moves, nor while a log (which has no scene) is shown. */
  get editLocked(): boolean {
    return this.running || this.replay !== null;
  }

  /** Manual driving works while a run is on or a robot is linked, never over a log. */
  get canTeleop(): boolean {
    return (this.running || this.robotLabel !== null) && !this.replay;
  }

  /** Whether this run has been played or stepped (or has scans): a stopped run reads Paused, not Ready. */
  get started(): boolean {
    return this.hasPlayed || (this.run.metrics?.scans ?? 0) > 0;
  }

  /** The scene or the settings changed: the worker gets them (and the run resets) at the next frame. */
  sceneEdited(): void {
    this.sceneDirty = true;
  }

  setSettings(s: Partial<RunSettings>): void {
    this.settings = { ...this.settings, ...s };
  }

  /** Sends the scene to the worker (resetting the run) if it changed; called once per frame. */
  pushScene(): void {
    if (!this.sceneDirty || this.replay || this.robotLabel) return;
    this.sceneDirty = false;
    this.hasPlayed = false;
    this.run.clear();
    this.host.cleared();
    this.pilot.send({ type: 'load', scene: this.host.scene(), settings: this.settings });
    this.pilot.send({ type: 'speed', speed: this.speed });
  }

  resetRun(): void {
    if (this.replay) return this.seek(0);
    this.sceneDirty = true;
    this.pushScene();
    this.setRunning(false);
  }

  setRunning(on: boolean): void {
    if (this.replay) return this.playReplay(on);
    this.pushScene();
    if (on) this.hasPlayed = true;
    this.pilot.send({ type: on ? 'play' : 'pause', seq: ++this.commandSeq });
    this.showRunning(on);
  }

  step(): void {
    if (this.replay) return this.seek(Math.min(this.bar.max, this.bar.index + 1));
    this.pushScene();
    this.hasPlayed = true;
    this.pilot.send({ type: 'step', scans: 1 });
  }

  setSpeed(speed: number): void {
    this.speed = speed;
    this.pilot.send({ type: 'speed', speed });
    this.host.changed();
  }

  fromWorker(m: FromWorker): void {
    switch (m.type) {
      case 'frame':
        this.run.apply(m);
        // A frame sent before the worker had the latest play or pause would undo it (and the next
        // Space would then toggle the wrong way): only an up-to-date frame says whether it runs.
        if (m.running !== this.running && (m.ack === undefined || m.ack === this.commandSeq)) this.showRunning(m.running);
        break;
      case 'error':
        this.host.notify(m.message, 'error');
        this.showRunning(false);
        // A log that could not be read or mapped: back to the scene, which was never touched.
        if (this.replay && this.replay.scans === 0) this.closeReplay();
        break;
      case 'notice':
        this.host.notify(m.message, m.level);
        break;
      case 'progress':
        Object.assign(this.bar, { progress: m.fraction, phase: m.phase, phaseText: progressText(m.phase, m.fraction, m.detail) });
        this.host.changed();
        break;
      case 'replay-ready':
        this.logReady(m.name, m.scans, m.duration);
        break;
      case 'mcap': {
        const done = this.pendingExports.get(m.id);
        this.pendingExports.delete(m.id);
        done?.(m.result);
        break;
      }
      case 'ready':
        break;
    }
  }

  /** The current run (the open log while one is replayed) as an MCAP file, written by the worker. */
  exportMcap(): Promise<McapExport> {
    const id = this.nextExportId++;
    return new Promise((resolve) => {
      this.pendingExports.set(id, resolve);
      this.pilot.send({ type: 'export-mcap', id });
    });
  }

  private showRunning(on: boolean): void {
    this.running = on;
    this.host.changed();
  }

  // ───────────────────────── log replay ─────────────────────────

  /** Reads a log file and hands it to the worker, which runs SLAM over it with progress. */
  async openLog(file: { name: string; size: number; arrayBuffer(): Promise<ArrayBuffer> }): Promise<void> {
    // The whole file is read into memory for the worker: its size is checked first.
    const big = tooLarge(file, MAX_APP_LOG_BYTES, "a log the app replays (use 'rumbo slam' for larger ones)");
    if (big) {
      this.host.notify(big, 'error');
      return;
    }
    this.stopReplayTimer();
    this.setRunning(false);
    Object.assign(this.bar, { open: true, name: file.name, state: 'loading', progress: 0, phaseText: 'Reading 0%', seekable: false });
    this.host.changed();
    const data = await file.arrayBuffer();
    this.run.clear();
    this.replay = { name: file.name, scans: 0, duration: 0 };
    this.host.cleared();
    this.host.changed();
    this.pilot.send({ type: 'replay-open', name: file.name, data, settings: this.settings }, [data]);
  }

  private logReady(name: string, scans: number, duration: number): void {
    this.replay = { name, scans, duration };
    const max = Math.max(0, scans - 1);
    Object.assign(this.bar, { max, index: max, seekable: true, state: 'done', phaseText: `Done: 100% (${scans} scans, ${duration.toFixed(0)} s of log)` });
    this.bar.label = timelineLabel(this.bar);
    this.host.changed();
    this.host.fit();
  }

  /** Shows scan `index` of the log: the trajectory up to it, that scan, the final map. */
  seek(index: number): void {
    if (!this.replay) return;
    this.bar.index = Math.max(0, Math.min(this.bar.max, index));
    this.pilot.send({ type: 'replay-seek', index });
    this.bar.label = timelineLabel(this.bar);
    this.host.changed();
  }

  /** Plays the log back from where the timeline is (from the start when at the end), or pauses it. */
  playReplay(on: boolean): void {
    this.stopReplayTimer();
    const bar = this.bar;
    if (!on || !this.replay) return;
    if (bar.index >= bar.max) this.seek(0);
    bar.playing = true;
    this.showRunning(true);
    const perTick = replayScansPerTick(this.speed);
    this.replayTimer = setInterval(() => {
      const v = bar.index + perTick;
      if (v >= bar.max) {
        this.seek(bar.max);
        this.stopReplayTimer();
      } else this.seek(v);
    }, REPLAY_TICK_MS);
  }

  get replayPlaying(): boolean {
    return this.replayTimer !== null;
  }

  private stopReplayTimer(): void {
    if (this.replayTimer) clearInterval(this.replayTimer);
    this.replayTimer = null;
    this.bar.playing = false;
    if (this.replay) this.showRunning(false);
    else this.host.changed();
  }

  /** Back to the scene, which the log never touched. */
  closeReplay(): void {
    if (!this.replay && !this.bar.open) return;
    this.stopReplayTimer();
    this.replay = null;
    this.bar.open = false;
    this.sceneDirty = true;
    this.pushScene();
    this.host.changed();
    this.host.fit();
  }

  // ───────────────────────── robot and manual driving ─────────────────────────

  /** Drives a robot over `port` (its link's bytes) from now on. */
  useRobot(port: MessagePort, params: RobotParams, label: string): void {
    this.closeReplay();
    this.robotLabel = label;
    this.run.clear();
    this.hasPlayed = true;
    this.pilot.send({ type: 'robot', port, params, label }, [port]);
    this.host.notify(`Driving ${label}`, 'info');
  }

  useSimulator(): void {
    if (!this.robotLabel) return;
    this.robotLabel = null;
    this.pilot.send({ type: 'simulator' });
    this.sceneDirty = true;
    this.pushScene();
    this.showRunning(false);
  }

  /** A manual-driving command held until the next; null hands control back to the planner. */
  teleop(cmd: DriveCommand | null): void {
    this.pilot.send({ type: 'teleop', cmd });
  }
}

function timelineLabel(bar: ReplayBar): string {
  return `scan ${bar.index + 1} / ${bar.max + 1}`;
}
