/**
 * The Pilot worker: runs the simulator (or the real robot over a MessagePort), SLAM and the
 * planner off the page's thread, paced to the chosen speed, and posts plain-data frames at
 * display rate. Also replays CARMEN logs through the same SLAM entry point.
 */
import type { Robot, SlamEngine } from '../../core/contracts.js';
import { type Pose2 } from '../../core/pose.js';
import type { Scene } from '../../scene/types.js';
import { Pilot, worldToMap } from '../../pilot/pilot.js';
import type { PilotFrame } from '../../pilot/frame.js';
import { stepOfFrame } from '../../io/mcap/run-writer.js';
import { SimRobot } from '../../sim/sim-robot.js';
import { makePlanner, makeSlam } from './factories.js';
import { FrameBuilder, truthToWorld } from './frame-builder.js';
import { DEFAULT_SPEED, type FromWorker, type McapExport, type Metrics, type Outcome, type RunSettings, type ToWorker } from './protocol.js';
import { ReplaySession } from './replay-session.js';
import { MAX_RECORDING_BYTES, mcapFileName, recordingFullMessage, SessionRecorder, type Recording } from './session-recorder.js';
import { makeSerialRobot } from './serial-link.js';
import { yieldTask } from './yield-task.js';

const post = (m: FromWorker, transfer: Transferable[] = []): void => (self as unknown as Worker).postMessage(m, transfer);

/** Frames go to the page at most this often [ms]: 30 Hz keeps motion smooth and leaves the page
 * (and a software compositor) time to spare. */
const FRAME_PERIOD_MS = 33;
/**
 * A simulated mission with no outcome after this long [s] ends as a timeout, like `rumbo sim`'s
 * default --max-seconds (a planner that neither arrives nor gives up must not run forever).
 */
const MAX_MISSION_SECONDS = 600;
/** At "as fast as possible" the loop yields to messages this often [ms]. */
const YIELD_PERIOD_MS = 12;

const sleep = (ms: number): Promise<void> => new Promise((r) => setTimeout(r, ms));

class RunSession {
  readonly pilot: Pilot;
  readonly slam: SlamEngine;
  readonly frames = new FrameBuilder();
  /** The run so far, for the MCAP export. */
  readonly recorder = new SessionRecorder();
  readonly worldFromMap: Pose2;
  last: PilotFrame | null = null;
  running = false;
  pendingSteps = 0;

  constructor(
    readonly robot: Robot,
    readonly scene: Scene,
    readonly settings: RunSettings,
    readonly mode: 'sim' | 'robot',
  ) {
    this.worldFromMap = { ...scene.start };
    this.slam = makeSlam(settings.slam, scene.noise.lidar);
    const planner = makePlanner(settings.planner, robot.params);
    this.pilot = new Pilot({
      robot,
      slam: this.slam,
      planner,
      goal: worldToMap(scene.start, scene.goal),
      worldFromMap: this.worldFromMap,
    });
  }

  /** Set when the mission ran out of simulated time. */
  timedOut: string | null = null;

  outcome(): Outcome {
    if (this.timedOut) return { kind: 'timeout', reason: this.timedOut };
    const o = this.last?.outcome;
    return o ? { kind: o.kind, reason: o.reason } : { kind: 'running' };
  }

  /** True once the mission is over (an outcome from the Pilot, or the time limit). */
  get finished(): boolean {
    return this.timedOut !== null || this.last?.outcome !== undefined;
  }

  metrics(): Metrics {
    const f = this.last;
    const m: Metrics = {
      time: f?.time ?? 0,
      scans: f?.step ?? 0,
      collisions: f?.metrics.collisions ?? 0,
      slamMs: f?.slam.elapsedMs ?? 0,
      slamMeanMs: f?.metrics.slamMsMean ?? 0,
      pathLengthM: f?.metrics.pathLengthM ?? 0,
    };
    if (f?.metrics.poseErrorM !== undefined) m.poseErrorM = f.metrics.poseErrorM;
    const ate = this.frames.ateM;
    if (ate !== undefined) m.ateM = ate;
    if (f) m.distanceToGoalM = f.metrics.goalDistanceM;
    if (f?.note) m.note = f.note;
    if (f?.slam.warning) m.warning = f.slam.warning;
    return m;
  }

  async step(): Promise<PilotFrame> {
    const f = await this.pilot.step();
    this.last = f;
    if (this.mode === 'sim' && f.mode === 'auto' && !f.outcome && f.time >= MAX_MISSION_SECONDS && !this.timedOut) {
      this.timedOut = `no outcome within ${MAX_MISSION_SECONDS} s of simulated time`;
      this.pilot.abort(this.timedOut);
    }
    if (this.recorder.add(stepOfFrame(f), this.slam.map) === 'filled') {
      post({ type: 'notice', level: 'warn', message: recordingFullMessage(this.recorder.summary()) });
    }
    this.frames.add({ time: f.time, stamp: f.scan.stamp, est: f.pose, odom: f.odometry, truthWorld: truthToWorld(this.worldFromMap, f.truth), poseErrorM: f.metrics.poseErrorM });
    return f;
  }

  post(force: boolean): void {
    const f = this.last;
    const { msg, transfer } = this.frames.build(
      {
        mode: this.mode,
        running: this.running,
        estPose: f?.pose ?? { x: 0, y: 0, theta: 0 },
        odomPose: f?.odometry ?? { x: 0, y: 0, theta: 0 },
        ...(f?.truth ? { truePose: truthToWorld(this.worldFromMap, f.truth)! } : {}),
        ...(f ? { scan: { ...f.scan } } : {}),
        ...(f?.path ? { path: f.path } : {}),
      },
      this.slam,
      this.metrics(),
      this.outcome(),
      force,
    );
    msg.ack = commandSeq;
    post(msg, transfer);
    if (this.frames.mapError && !this.mapErrorShown) {
      this.mapErrorShown = true;
      post({ type: 'notice', level: 'warn', message: `The ${this.slam.name} SLAM map cannot be drawn (${this.frames.mapError}); the run goes on.` });
    }
  }

  private mapErrorShown = false;

  /** What the MCAP export needs of this run. */
  recording(): Recording {
    const { scene, settings } = this;
    return {
      recorder: this.recorder,
      map: this.slam.map,
      name: mcapFileName({ kind: this.mode, scene: scene.name, seed: scene.seed }),
      metadata: { source: 'rumbo app', mode: this.mode, scene: scene.name, seed: String(scene.seed), slam: settings.slam, planner: settings.planner },
    };
  }

  async close(): Promise<void> {
    this.running = false;
    try {
      await this.robot.close();
    } catch {
      // Closing a robot that is already gone is fine.
    }
  }
}

let session: RunSession | null = null;
let replay: ReplaySession | null = null;
let lastScene: { scene: Scene; settings: RunSettings } | null = null;
/** Simulated seconds per wall second; 0 = as fast as possible. */
let speed = DEFAULT_SPEED;
/** Bumps on every reset so a loop still awaiting a step drops its result. */
let generation = 0;
let looping = false;
/** The last play or pause command applied (its seq): every frame says it. */
let commandSeq = 0;
let anchor = { wall: 0, sim: 0 };

function fail(message: string): void {
  if (session) {
    session.running = false;
    // Whatever failed (the Pilot stops the wheels on its own errors; a recorder's comes after), the wheels stop.
    try {
      session.robot.stop();
    } catch {
      // The robot is gone: nothing to stop.
    }
  }
  post({ type: 'error', message });
}

function newSimSession(scene: Scene, settings: RunSettings): void {
  generation++;
  const old = session;
  session = null;
  void old?.close();
  try {
    const robot = new SimRobot(scene);
    session = new RunSession(robot, scene, settings, 'sim');
  } catch (e) {
    fail(`could not start the simulation: ${(e as Error).message}`);
    return;
  }
  session.post(true);
}

function resetAnchor(): void {
  anchor = { wall: performance.now(), sim: session?.last?.time ?? 0 };
}

async function loop(): Promise<void> {
  if (looping) return;
  looping = true;
  const gen = generation;
  let lastPost = 0;
  let lastYield = performance.now();
  resetAnchor();
  try {
    while (session && generation === gen && (session.running || session.pendingSteps > 0)) {
      const s = session;
      const stepping = !s.running && s.pendingSteps > 0;
      // Pace to the chosen speed (the real robot paces itself: it waits for its scans).
      if (!stepping && s.mode === 'sim' && speed > 0) {
        const target = anchor.sim + ((performance.now() - anchor.wall) / 1000) * speed;
        const ahead = (s.last?.time ?? 0) - target;
        if (ahead > 0) {
          await sleep(Math.min(FRAME_PERIOD_MS, (ahead / speed) * 1000));
          continue;
        }
        // Far behind (the machine cannot keep up): do not try to catch up in a burst.
        if (ahead < -1) resetAnchor();
      }
      let f: PilotFrame;
      try {
        f = await s.step();
      } catch (e) {
        fail(`the run stopped: ${(e as Error).message}`);
        break;
      }
      if (generation !== gen || session !== s) break;
      if (stepping) s.pendingSteps--;
      if (f.outcome || s.finished) {
        s.running = false;
        s.pendingSteps = 0;
        if (f.outcome?.kind === 'disconnected') post({ type: 'notice', message: `Robot disconnected: ${f.outcome.reason}. The run is paused.`, level: 'error' });
      }
      const now = performance.now();
      if (now - lastPost >= FRAME_PERIOD_MS || !s.running) {
        lastPost = now;
        s.post(!s.running);
      }
      if (now - lastYield >= YIELD_PERIOD_MS || s.mode === 'robot') {
        lastYield = now;
        await yieldTask();
      }
    }
  } finally {
    looping = false;
  }
  if (session && generation === gen) session.post(true);
  // A reset or play during the last await: start again for the new state.
  if (session && (session.running || session.pendingSteps > 0) && !looping) void loop();
}

async function useRobot(port: MessagePort, params: import('../../core/params.js').RobotParams, label: string): Promise<void> {
  generation++;
  const old = session;
  session = null;
  await old?.close();
  replay = null;
  try {
    const robot = await makeSerialRobot(port, params, label);
    const scene = lastScene?.scene;
    if (!scene) throw new Error('no scene loaded');
    session = new RunSession(robot, scene, lastScene!.settings, 'robot');
  } catch (e) {
    fail(`could not drive ${label}: ${(e as Error).message}`);
    return;
  }
  session.post(true);
}

/** Writes the current run (the replayed log while one is open) as MCAP and posts it to the page. */
async function exportMcap(id: number): Promise<void> {
  const rec = replay ? replay.recording() : session?.recording();
  let result: McapExport;
  if (!rec || rec.recorder.size === 0) {
    result = { ok: false, message: 'Nothing recorded yet: run the robot or replay a log first' };
  } else {
    try {
      const summary = rec.recorder.summary();
      const { bytes, counts } = await rec.recorder.toMcap({ metadata: rec.metadata, ...(rec.map ? { liveMap: rec.map } : {}) });
      const data = bytes.byteLength === bytes.buffer.byteLength ? (bytes.buffer as ArrayBuffer) : bytes.slice().buffer;
      result = { ok: true, name: rec.name, data, scans: counts.scan, maps: counts.map, seconds: summary.lastStamp - summary.firstStamp, capped: summary.capped, capBytes: MAX_RECORDING_BYTES };
      post({ type: 'mcap', id, result }, [data]);
      return;
    } catch (e) {
      result = { ok: false, message: `The MCAP could not be written: ${(e as Error).message}` };
    }
  }
  post({ type: 'mcap', id, result });
}

self.onmessage = (e: MessageEvent<ToWorker>) => {
  const m = e.data;
  switch (m.type) {
    case 'load':
      replay = null;
      lastScene = { scene: m.scene, settings: m.settings };
      newSimSession(m.scene, m.settings);
      break;
    case 'play':
      commandSeq = m.seq;
      if (!session) return;
      if (session.finished) {
        // Play after an outcome starts the mission again from the start.
        if (session.mode === 'sim' && lastScene) newSimSession(lastScene.scene, lastScene.settings);
        if (!session) return;
      }
      session.running = true;
      resetAnchor();
      void loop();
      break;
    case 'pause':
      commandSeq = m.seq;
      if (!session) return;
      session.running = false;
      session.post(true);
      break;
    case 'step':
      if (!session || session.finished) return;
      session.pendingSteps += Math.max(1, Math.floor(m.scans));
      void loop();
      break;
    case 'speed':
      speed = m.speed;
      resetAnchor();
      break;
    case 'teleop':
      if (!session) return;
      if (m.cmd) {
        session.pilot.setMode('teleop');
        session.pilot.teleop(m.cmd);
      } else {
        session.pilot.teleop({ left: 0, right: 0 });
        session.pilot.setMode('auto');
      }
      break;
    case 'robot':
      void useRobot(m.port, m.params, m.label);
      break;
    case 'simulator':
      if (lastScene) newSimSession(lastScene.scene, lastScene.settings);
      break;
    case 'replay-open': {
      generation++;
      const old = session;
      session = null;
      void old?.close();
      const r = new ReplaySession(m.name, m.settings, post);
      replay = r;
      void r.open(new Uint8Array(m.data)).catch((err: unknown) => {
        if (replay === r) post({ type: 'error', message: `${m.name}: ${(err as Error).message}` });
      });
      break;
    }
    case 'replay-seek':
      replay?.seek(m.index);
      break;
    case 'export-mcap':
      void exportMcap(m.id);
      break;
  }
};

post({ type: 'ready' });
