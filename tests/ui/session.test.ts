import { MAX_APP_LOG_BYTES } from '../../src/core/limits.js';
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { getPreset } from '../../src/scene/presets.js';
import type { Scene } from '../../src/scene/types.js';
import type { FrameMsg, ToWorker } from '../../src/ui/run/protocol.js';
import { RunState } from '../../src/ui/run/run-state.js';
import { replayScansPerTick, Session, type SessionHost } from '../../src/ui/shell/session.js';

interface Rig {
  session: Session;
  run: RunState;
  sent: ToWorker[];
  transfers: Transferable[][];
  notes: { message: string; level: string }[];
  counts: { changed: number; cleared: number; fit: number };
}

function rig(scene: Scene = getPreset('seed-floor')!): Rig {
  const run = new RunState();
  const sent: ToWorker[] = [];
  const transfers: Transferable[][] = [];
  const notes: { message: string; level: string }[] = [];
  const counts = { changed: 0, cleared: 0, fit: 0 };
  const host: SessionHost = {
    scene: () => scene,
    notify: (message, level) => notes.push({ message, level }),
    changed: () => counts.changed++,
    cleared: () => counts.cleared++,
    fit: () => counts.fit++,
  };
  const session = new Session(run, { send: (m, t = []) => (sent.push(m), transfers.push(t)) }, host, { slam: 'grid', planner: 'grid' });
  return { session, run, sent, transfers, notes, counts };
}

const types = (sent: ToWorker[]): string[] => sent.map((m) => m.type);

function frame(running: boolean, scans: number, ack?: number): FrameMsg {
  const empty = new Float64Array(0);
  return {
    type: 'frame',
    mode: 'sim',
    running,
    ...(ack === undefined ? {} : { ack }),
    estPose: { x: 0, y: 0, theta: 0 },
    odomPose: { x: 0, y: 0, theta: 0 },
    traj: { from: 0, est: empty, odom: empty, truth: empty, t: empty, stamp: empty, err: empty },
    metrics: { time: scans * 0.2, scans, collisions: 0, slamMs: 1, slamMeanMs: 1, pathLengthM: 0 },
    outcome: { kind: 'running' },
  };
}

const logFile = (name = 'aces.log', size = 8) => ({ name, size, arrayBuffer: async () => new ArrayBuffer(size) });

describe('Session: the page side of a simulated run', () => {
  it('sends the scene once, and again (resetting the run) only after an edit', () => {
    const r = rig();
    r.session.pushScene();
    expect(types(r.sent)).toEqual(['load', 'speed']);
    r.session.pushScene();
    expect(r.sent).toHaveLength(2);
    const v = r.run.version;
    r.session.setSettings({ slam: 'seed' });
    r.session.sceneEdited();
    r.session.pushScene();
    expect(r.sent[2]).toMatchObject({ type: 'load', settings: { slam: 'seed', planner: 'grid' } });
    expect(r.run.version).toBeGreaterThan(v);
    expect(r.counts.cleared).toBe(2);
  });

  it('plays, pauses and steps; editing is locked while it runs; a played run reads as started', () => {
    const r = rig();
    expect(r.session.started).toBe(false);
    r.session.setRunning(true);
    expect(types(r.sent)).toEqual(['load', 'speed', 'play']);
    expect(r.session.running).toBe(true);
    expect(r.session.editLocked).toBe(true);
    expect(r.session.canTeleop).toBe(true);
    r.session.setRunning(false);
    expect(r.sent.at(-1)).toEqual({ type: 'pause', seq: 2 });
    expect(r.session.editLocked).toBe(false);
    expect(r.session.canTeleop).toBe(false);
    expect(r.session.started).toBe(true);
    r.session.step();
    expect(r.sent.at(-1)).toEqual({ type: 'step', scans: 1 });
    r.session.setSpeed(0);
    expect(r.sent.at(-1)).toEqual({ type: 'speed', speed: 0 });
    // Reset sends the scene again (a fresh run) and pauses.
    r.session.resetRun();
    expect(types(r.sent.slice(-3))).toEqual(['load', 'speed', 'pause']);
    expect(r.sent.at(-2)).toEqual({ type: 'speed', speed: 0 });
    expect(r.session.started).toBe(false);
  });

  it('follows the worker: its frames set running, its errors stop the run with the message', () => {
    const r = rig();
    r.session.fromWorker(frame(true, 3));
    expect(r.session.running).toBe(true);
    expect(r.run.metrics?.scans).toBe(3);
    expect(r.session.started).toBe(true);
    r.session.fromWorker({ type: 'error', message: 'the run stopped: boom' });
    expect(r.session.running).toBe(false);
    expect(r.notes).toEqual([{ message: 'the run stopped: boom', level: 'error' }]);
    r.session.fromWorker({ type: 'notice', message: 'map cannot be drawn', level: 'warn' });
    expect(r.notes.at(-1)).toEqual({ message: 'map cannot be drawn', level: 'warn' });
  });

  it('a frame the worker sent before it had the latest play or pause does not undo it, so Space toggles the right way', () => {
    const r = rig();
    r.session.setRunning(true); // play, seq 1
    // The frame of the load, sent before the worker saw the play: it says "not running".
    r.session.fromWorker(frame(false, 0, 0));
    expect(r.session.running).toBe(true);
    r.session.fromWorker(frame(true, 2, 1));
    r.session.setRunning(!r.session.running); // Space: pause, seq 2
    expect(r.sent.at(-1)).toEqual({ type: 'pause', seq: 2 });
    // A frame still in flight from before the pause.
    r.session.fromWorker(frame(true, 3, 1));
    expect(r.session.running).toBe(false);
    r.session.fromWorker(frame(false, 3, 2));
    expect(r.session.running).toBe(false);
    // The worker stopping on its own (an outcome) after the page's latest command is believed.
    r.session.setRunning(true); // seq 3
    r.session.fromWorker(frame(true, 4, 3));
    r.session.fromWorker(frame(false, 5, 3));
    expect(r.session.running).toBe(false);
  });
});

describe('Session: a log replay', () => {
  beforeEach(() => vi.useFakeTimers());
  afterEach(() => vi.useRealTimers());

  async function openReady(r: Rig, scans = 440): Promise<void> {
    await r.session.openLog(logFile());
    r.session.fromWorker({ type: 'progress', phase: 'slam', fraction: 0.5, detail: 'scan 220 of 440' });
    expect(r.session.bar.phaseText).toBe('SLAM 50% scan 220 of 440');
    r.session.fromWorker({ type: 'replay-ready', name: 'aces.log', scans, duration: 250.4 });
  }

  it('reads the file into the worker with progress, then the timeline seeks and the run controls drive it', async () => {
    const r = rig();
    await r.session.openLog(logFile());
    const open = r.sent.at(-1)!;
    expect(open).toMatchObject({ type: 'replay-open', name: 'aces.log', settings: { slam: 'grid' } });
    // The bytes are transferred, not copied.
    expect(r.transfers.at(-1)).toEqual([(open as { data: ArrayBuffer }).data]);
    expect(r.session.bar).toMatchObject({ open: true, state: 'loading', phaseText: 'Reading 0%', seekable: false });
    expect(r.session.editLocked).toBe(true);
    r.session.fromWorker({ type: 'replay-ready', name: 'aces.log', scans: 440, duration: 250.4 });
    expect(r.session.bar).toMatchObject({ state: 'done', index: 439, max: 439, seekable: true, label: 'scan 440 / 440', phaseText: 'Done: 100% (440 scans, 250 s of log)' });
    expect(r.counts.fit).toBe(1);
    // Edits made meanwhile wait: the worker holds the log, not the scene.
    r.session.sceneEdited();
    r.session.pushScene();
    expect(r.sent.at(-1)!.type).toBe('replay-open');
    r.session.resetRun();
    expect(r.sent.at(-1)).toEqual({ type: 'replay-seek', index: 0 });
    r.session.step();
    expect(r.sent.at(-1)).toEqual({ type: 'replay-seek', index: 1 });
    expect(r.session.bar.label).toBe('scan 2 / 440');
    r.session.seek(10_000);
    expect(r.session.bar.index).toBe(439);
    expect(r.session.canTeleop).toBe(false);
  });

  it('plays back at the chosen speed from where the timeline is, and stops at the end', async () => {
    const r = rig();
    await openReady(r, 100);
    r.session.seek(20);
    r.session.setRunning(true);
    expect(r.session.replayPlaying).toBe(true);
    expect(r.session.running).toBe(true);
    // 16×: 80 scans/s, 4 per 50 ms tick.
    vi.advanceTimersByTime(500);
    expect(r.session.bar.index).toBe(60);
    r.session.setRunning(false);
    expect(r.session.replayPlaying).toBe(false);
    vi.advanceTimersByTime(500);
    expect(r.session.bar.index).toBe(60);
    r.session.setRunning(true);
    vi.advanceTimersByTime(2000);
    expect(r.session.bar.index).toBe(99);
    expect(r.session.replayPlaying).toBe(false);
    expect(r.session.running).toBe(false);
    // Play at the end starts over from the first scan.
    r.session.playReplay(true);
    expect(r.sent.filter((m) => m.type === 'replay-seek').at(-1)).toEqual({ type: 'replay-seek', index: 0 });
  });

  it('closing the log brings the scene back to the worker and the view', async () => {
    const r = rig();
    await openReady(r);
    const fits = r.counts.fit;
    r.session.closeReplay();
    expect(r.session.replay).toBeNull();
    expect(r.session.bar.open).toBe(false);
    expect(r.sent.at(-1)!.type).toBe('speed');
    expect(r.sent.at(-2)!.type).toBe('load');
    expect(r.counts.fit).toBe(fits + 1);
    const n = r.sent.length;
    r.session.closeReplay();
    expect(r.sent).toHaveLength(n);
  });

  it('a file that is not a log: the error is shown and the scene comes back by itself', async () => {
    const r = rig();
    r.session.pushScene();
    await r.session.openLog(logFile('notes.log'));
    r.session.fromWorker({ type: 'error', message: 'notes.log: no laser scans in this file' });
    expect(r.notes.at(-1)).toEqual({ message: 'notes.log: no laser scans in this file', level: 'error' });
    expect(r.session.replay).toBeNull();
    expect(r.session.bar.open).toBe(false);
    expect(r.sent.at(-2)!.type).toBe('load');
  });

  it('a log larger than the app holds is refused before it is read, and nothing is sent', async () => {
    const r = rig();
    r.session.pushScene();
    const n = r.sent.length;
    let read = false;
    await r.session.openLog({ name: 'huge.log.gz', size: MAX_APP_LOG_BYTES + 1, arrayBuffer: async () => ((read = true), new ArrayBuffer(0)) });
    expect(read).toBe(false);
    expect(r.sent).toHaveLength(n);
    expect(r.notes.at(-1)!.message).toMatch(/^huge\.log\.gz: 536\.9 MB is too large for a log the app replays/);
    expect(r.session.bar.open).toBe(false);
  });

  it('advances a whole number of scans per tick: 5 scans/s at 1×, 100 at most', () => {
    expect(replayScansPerTick(1)).toBe(1);
    expect(replayScansPerTick(4)).toBe(1);
    expect(replayScansPerTick(16)).toBe(4);
    expect(replayScansPerTick(0)).toBe(5);
    expect(replayScansPerTick(1000)).toBe(5);
  });
});

describe('Session: the robot link', () => {
  it('drives the robot over its port; the scene stays put until back in the simulator', () => {
    const r = rig();
    r.session.pushScene();
    const { port1 } = new MessageChannel();
    r.session.useRobot(port1, getPreset('seed-floor')!.robot, 'Due on USB');
    expect(r.sent.at(-1)).toMatchObject({ type: 'robot', label: 'Due on USB' });
    expect(r.transfers.at(-1)).toEqual([port1]);
    expect(r.notes.at(-1)).toEqual({ message: 'Driving Due on USB', level: 'info' });
    expect(r.session.canTeleop).toBe(true);
    r.session.sceneEdited();
    r.session.pushScene();
    expect(r.sent.at(-1)!.type).toBe('robot');
    r.session.useSimulator();
    expect(types(r.sent.slice(-3))).toEqual(['simulator', 'load', 'speed']);
    expect(r.session.robotLabel).toBeNull();
    port1.close();
  });
});
