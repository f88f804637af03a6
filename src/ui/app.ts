import { IDENTITY_POSE, type Pose2 } from '../core/pose.js';
import type { RobotParams } from '../core/params.js';
import { getPreset, parseScene, PRESET_NAMES, serializeScene } from '../io/scene/index.js';
import { formatSceneError, type Scene } from '../io/scene/types.js';
import type { RobotUiHost } from './robot/host.js';
import { SceneDoc, type DocChange } from './editor/scene-doc.js';
import { EditorTools, TOOLS, type ToolName } from './editor/tools.js';
import { ViewTransform } from './frames/view-transform.js';
import { createLayerRegistry } from './layers/index.js';
import type { DrawContext } from './layers/draw-context.js';
import { CanvasView } from './canvas-view.js';
import { RunState } from './run/run-state.js';
import { PilotClient } from './run/pilot-client.js';
import { DEFAULT_RUN_SETTINGS, type FromWorker, type RunSettings } from './run/protocol.js';
import { decodeRun, encodeRun } from './share/url-codec.js';
import { Autosave } from './share/autosave.js';
import { download } from './share/download.js';
import { mapPng, mapYamlPgm, trajectoryTsv } from './share/exports.js';
import { MetricsPanel } from './panels/metrics-panel.js';
import { ErrorChart } from './panels/error-chart.js';
import { outcomeText } from './panels/outcome-badge.js';
import { fillShortcutTable } from './panels/shortcuts.js';
import { toast } from './panels/toast.js';
import { teleopCommand, TELEOP_KEYS } from './teleop-keys.js';
import type { View3D } from './view3d/view3d.js';

function $<T extends HTMLElement = HTMLElement>(id: string): T {
  const el = document.getElementById(id);
  if (!el) throw new Error(`index.html lacks #${id}`);
  return el as T;
}

/** An empty world for log replay: the log's own frame is the map frame. */
function replayScene(base: Scene): Scene {
  return { ...base, name: 'log', walls: [], start: { ...IDENTITY_POSE }, goal: { x: 0, y: 0 } };
}

/** Settings that are not part of the scene file, kept in the link and in storage. */
function readSettings(raw: Record<string, unknown> | undefined): RunSettings {
  const s = { ...DEFAULT_RUN_SETTINGS };
  if (raw?.slam === 'seed' || raw?.slam === 'grid') s.slam = raw.slam;
  if (raw?.planner === 'bug' || raw?.planner === 'grid') s.planner = raw.planner;
  return s;
}

export class App {
  readonly view = new ViewTransform();
  readonly doc: SceneDoc;
  readonly tools: EditorTools;
  readonly layers = createLayerRegistry();
  readonly run = new RunState();
  readonly pilot = new PilotClient();
  readonly canvasView: CanvasView;
  settings: RunSettings;
  /** Simulated seconds per wall second, 0 = as fast as possible. */
  speed = 16;
  private started = false;
  private sceneDirty = true;
  private readonly autosave: Autosave;
  private readonly metrics: MetricsPanel;
  private readonly chart: ErrorChart;
  private lastPanelUpdate = 0;
  private drawnRunVersion = -1;
  private view3d: View3D | null = null;
  private view3dLoading = false;
  private replay: { name: string; scans: number; duration: number } | null = null;
  private replayTimer: ReturnType<typeof setInterval> | null = null;
  private robotLabel: string | null = null;
  private readonly held = new Set<string>();
  private readonly toasts = $('toasts');

  constructor() {
    let storage: Storage | null;
    try {
      storage = window.localStorage;
    } catch {
      storage = null;
    }
    this.autosave = new Autosave(storage);
    const { scene, settings } = this.initialScene();
    this.settings = settings;
    this.doc = new SceneDoc(scene);
    const canvas = $<HTMLCanvasElement>('canvas2d');
    // A CPU-rastered canvas: vector drawing this simple is faster on the CPU than through a software GL (SwiftShader, VMs).
    const ctx = canvas.getContext('2d', { willReadFrequently: true });
    if (!ctx) throw new Error('this browser cannot draw on a 2D canvas');
    this.canvasView = new CanvasView(canvas, this.view, this.layers, () => this.drawContext(ctx));
    this.tools = new EditorTools(canvas, this.view, this.doc, {
      redraw: () => this.canvasView.requestDraw(),
      measured: (m) => {
        $('status-measure').textContent = `Measured: ${m.toFixed(3)} m`;
      },
      status: (t) => {
        $('status-hint').textContent = t;
      },
    });
    canvas.addEventListener('pointermove', (e) => {
      const p = this.view.toWorld(e.offsetX, e.offsetY);
      $('status-cursor').textContent = `x ${p.x.toFixed(2)} m, y ${p.y.toFixed(2)} m`;
    });
    this.metrics = new MetricsPanel($('metrics'));
    this.chart = new ErrorChart($<HTMLCanvasElement>('chart'));

    this.doc.onChange((why) => this.sceneChanged(why));
    this.pilot.on((m) => this.fromWorker(m));
    this.canvasView.onFrame(() => this.frame());

    this.buildToolbar();
    this.buildRunPanel();
    this.buildLayerPanel();
    this.buildFiles();
    this.buildViews();
    this.buildKeys();
    fillShortcutTable($<HTMLTableElement>('shortcuts'));
    this.tools.setTool('wall');
    this.syncSceneControls();
    requestAnimationFrame(() => this.fitScene());
    this.mountRobotUi();
  }

  // ───────────────────────── scene sources ─────────────────────────

  private initialScene(): { scene: Scene; settings: RunSettings } {
    const fallback = getPreset('seed-floor')!;
    const fromHash = decodeRun(location.hash);
    if (fromHash.ok === true) {
      const r = parseScene(fromHash.run.scene);
      if (r.ok) return { scene: r.scene, settings: readSettings(fromHash.run.settings) };
      queueMicrotask(() => this.notify(`The link's scene was not loaded: ${r.errors.map(formatSceneError).join('; ')}`, 'error'));
    } else if (fromHash.ok === false) {
      const err = fromHash.error;
      queueMicrotask(() => this.notify(`The link was not loaded: ${err}`, 'error'));
    }
    const saved = this.autosave.load();
    if (saved) {
      try {
        const obj = JSON.parse(saved) as { scene: unknown; settings?: Record<string, unknown> };
        const r = parseScene(obj.scene);
        if (r.ok) return { scene: r.scene, settings: readSettings(obj.settings) };
      } catch {
        // A damaged autosave is dropped: the preset loads instead.
      }
    }
    return { scene: fallback, settings: { ...DEFAULT_RUN_SETTINGS } };
  }

  /** Loads scene JSON text from a file or a drop; on any problem the current scene stays. */
  importSceneText(text: string, source: string): boolean {
    const r = parseScene(text);
    if (!r.ok) {
      const first = r.errors.slice(0, 4).map(formatSceneError).join('; ');
      const more = r.errors.length > 4 ? ` (and ${r.errors.length - 4} more)` : '';
      this.notify(`${source} was not loaded: ${first}${more}`, 'error');
      return false;
    }
    this.closeReplay();
    this.doc.load(r.scene);
    this.fitScene();
    this.notify(`Loaded ${r.scene.name} (${r.scene.walls.length} walls) from ${source}`, 'info');
    return true;
  }

  loadPreset(name: string): void {
    const s = getPreset(name);
    if (!s) {
      this.notify(`No preset '${name}'`, 'error');
      return;
    }
    this.closeReplay();
    this.doc.load(s);
    this.fitScene();
  }

  fitScene(): void {
    const s = this.currentScene();
    let minX = Math.min(s.start.x, s.goal.x);
    let maxX = Math.max(s.start.x, s.goal.x);
    let minY = Math.min(s.start.y, s.goal.y);
    let maxY = Math.max(s.start.y, s.goal.y);
    for (const w of s.walls) {
      minX = Math.min(minX, w[0], w[2]);
      maxX = Math.max(maxX, w[0], w[2]);
      minY = Math.min(minY, w[1], w[3]);
      maxY = Math.max(maxY, w[1], w[3]);
    }
    if (this.replay && this.run.grid) {
      const g = this.run.grid;
      minX = g.originX;
      minY = g.originY;
      maxX = g.originX + g.width * g.resolution;
      maxY = g.originY + g.height * g.resolution;
    }
    if (maxX - minX < 2) {
      minX -= 2;
      maxX += 2;
    }
    if (maxY - minY < 2) {
      minY -= 2;
      maxY += 2;
    }
    this.view.fit(minX, minY, maxX, maxY);
    this.canvasView.requestDraw();
  }

  /** What the views draw: the edited scene, or an empty world while a log replays. */
  currentScene(): Scene {
    if (!this.replay) return this.doc.scene;
    if (this.replaySceneCache?.base !== this.doc.scene) this.replaySceneCache = { base: this.doc.scene, scene: replayScene(this.doc.scene) };
    return this.replaySceneCache.scene;
  }

  private replaySceneCache: { base: Scene; scene: Scene } | null = null;

  private sceneChanged(why: DocChange): void {
    this.canvasView.requestDraw();
    this.syncEditButtons();
    if (why === 'selection') return;
    this.syncSceneControls();
    this.sceneDirty = true;
    this.autosave.schedule(() => JSON.stringify({ scene: this.doc.scene, settings: this.settings }));
  }

  /** Sends the scene to the worker (resetting the run) once per frame at most. */
  private pushScene(): void {
    if (!this.sceneDirty || this.replay || this.robotLabel) return;
    this.sceneDirty = false;
    this.started = false;
    this.run.clear();
    this.chart.invalidate();
    this.pilot.send({ type: 'load', scene: this.doc.scene, settings: this.settings });
    this.pilot.send({ type: 'speed', speed: this.speed });
  }

  resetRun(): void {
    if (this.replay) {
      this.seekReplay(0);
      return;
    }
    this.sceneDirty = true;
    this.pushScene();
    this.setRunning(false);
  }

  // ───────────────────────── worker ─────────────────────────

  private fromWorker(m: FromWorker): void {
    switch (m.type) {
      case 'frame':
        this.run.apply(m);
        if (m.running !== this.runningUi) this.setRunningUi(m.running);
        break;
      case 'error':
        this.notify(m.message, 'error');
        this.setRunningUi(false);
        // A log that could not be read or mapped: back to the scene, which was never touched.
        if (this.replay && this.replay.scans === 0) this.closeReplay();
        break;
      case 'notice':
        this.notify(m.message, m.level);
        break;
      case 'progress': {
        const bar = $<HTMLProgressElement>('replay-progress');
        bar.value = m.fraction;
        bar.dataset.phase = m.phase;
        $('replay-phase').textContent = `${m.phase === 'load' ? 'Reading' : 'SLAM'} ${(m.fraction * 100).toFixed(0)}% ${m.detail}`;
        break;
      }
      case 'replay-ready': {
        this.replay = { name: m.name, scans: m.scans, duration: m.duration };
        const tl = $<HTMLInputElement>('timeline');
        tl.max = String(Math.max(0, m.scans - 1));
        tl.value = tl.max;
        tl.disabled = false;
        $<HTMLButtonElement>('replay-play').disabled = false;
        $('replay-phase').textContent = `Done: 100% (${m.scans} scans, ${m.duration.toFixed(0)} s of log)`;
        $('replay').dataset.state = 'done';
        this.updateTimelineLabel();
        this.fitScene();
        break;
      }
      case 'ready':
        break;
    }
  }

  private runningUi = false;

  private setRunningUi(on: boolean): void {
    this.runningUi = on;
    const b = $<HTMLButtonElement>('play');
    b.textContent = on ? 'Pause' : 'Play';
    b.setAttribute('aria-pressed', String(on));
    // No editing while the robot moves, nor while a log (which has no scene) is shown.
    this.tools.locked = on || this.replay !== null;
  }

  setRunning(on: boolean): void {
    if (this.replay) {
      this.toggleReplayPlayback(on);
      return;
    }
    this.pushScene();
    if (on) this.started = true;
    this.pilot.send({ type: on ? 'play' : 'pause' });
    this.setRunningUi(on);
  }

  step(): void {
    if (this.replay) {
      const tl = $<HTMLInputElement>('timeline');
      this.seekReplay(Math.min(Number(tl.max), Number(tl.value) + 1));
      return;
    }
    this.pushScene();
    this.started = true;
    this.pilot.send({ type: 'step', scans: 1 });
  }

  setSpeed(speed: number): void {
    this.speed = speed;
    this.pilot.send({ type: 'speed', speed });
    const radio = document.querySelector<HTMLInputElement>(`input[name=speed][value="${speed}"]`);
    if (radio) radio.checked = true;
  }

  // ───────────────────────── per frame ─────────────────────────

  private frame(): void {
    this.pushScene();
    if (this.run.version !== this.drawnRunVersion) {
      this.drawnRunVersion = this.run.version;
      this.canvasView.requestDraw();
    }
    const now = performance.now();
    if (now - this.lastPanelUpdate > 200) {
      this.lastPanelUpdate = now;
      this.metrics.update(this.run.metrics, this.canvasView.fps);
      this.chart.draw(this.run.times, this.run.errors);
      const o = this.replay
        ? { kind: this.replayTimer ? 'running' : 'idle', text: `Log replay: ${this.replay.name}` }
        : outcomeText(this.run.outcome, this.runningUi, this.started || (this.run.metrics?.scans ?? 0) > 0);
      const el = $('outcome');
      if (el.textContent !== o.text) {
        el.textContent = o.text;
        el.title = o.text;
      }
      el.dataset.kind = o.kind;
      $('status-fps').textContent = `${this.canvasView.fps.toFixed(0)} fps`;
    }
    this.view3d?.update(this.currentScene(), this.run, this.mapToWorld());
  }

  mapToWorld(): Pose2 {
    return this.replay ? IDENTITY_POSE : this.doc.scene.start;
  }

  private drawContext(ctx: CanvasRenderingContext2D): DrawContext {
    return {
      ctx,
      view: this.view,
      scene: this.currentScene(),
      run: this.run,
      mapToWorld: this.mapToWorld(),
      selection: this.doc.selection,
      overlay: this.tools.overlay,
      replay: this.replay !== null,
    };
  }

  // ───────────────────────── UI building ─────────────────────────

  private buildToolbar(): void {
    const host = $('tools');
    for (const t of TOOLS) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = t.label;
      b.dataset.tool = t.id;
      b.title = `${t.hint} (${t.key})`;
      b.setAttribute('aria-pressed', 'false');
      b.addEventListener('click', () => this.selectTool(t.id));
      host.appendChild(b);
    }
    const snap = $<HTMLSelectElement>('snap');
    this.tools.gridM = Number(snap.value);
    snap.addEventListener('change', () => {
      this.tools.gridM = Number(snap.value);
    });
    $('undo').addEventListener('click', () => this.doc.undo());
    $('redo').addEventListener('click', () => this.doc.redo());
    $('delete').addEventListener('click', () => this.doc.deleteSelection());
    $('clear').addEventListener('click', () => {
      if (this.doc.scene.walls.length) this.doc.deleteWalls(this.doc.scene.walls.map((_, i) => i));
    });
    const preset = $<HTMLSelectElement>('preset');
    for (const name of PRESET_NAMES) {
      const o = document.createElement('option');
      o.value = name;
      o.textContent = getPreset(name)?.name ?? name;
      preset.appendChild(o);
    }
    $('load-preset').addEventListener('click', () => this.loadPreset(preset.value));
    this.syncEditButtons();
  }

  selectTool(t: ToolName): void {
    this.tools.setTool(t);
    for (const b of document.querySelectorAll<HTMLButtonElement>('#tools button')) b.setAttribute('aria-pressed', String(b.dataset.tool === t));
  }

  private syncEditButtons(): void {
    $<HTMLButtonElement>('undo').disabled = !this.doc.canUndo();
    $<HTMLButtonElement>('redo').disabled = !this.doc.canRedo();
    $<HTMLButtonElement>('delete').disabled = this.doc.selection.size === 0;
    const n = this.doc.scene.walls.length;
    $('status-walls').textContent = `${n} wall${n === 1 ? '' : 's'}`;
  }

  /** Puts the scene's seed and noise models into the run panel's inputs. */
  private syncSceneControls(): void {
    const s = this.doc.scene;
    const seed = $<HTMLInputElement>('seed');
    if (Number(seed.value) !== s.seed) seed.value = String(s.seed);
    $<HTMLSelectElement>('lidar-noise').value = s.noise.lidar.model;
    $<HTMLSelectElement>('odom-noise').value = s.noise.odometry.model;
    $<HTMLSelectElement>('slam').value = this.settings.slam;
    $<HTMLSelectElement>('planner').value = this.settings.planner;
  }

  private buildRunPanel(): void {
    $('play').addEventListener('click', () => this.setRunning(!this.runningUi));
    $('step').addEventListener('click', () => this.step());
    $('reset').addEventListener('click', () => this.resetRun());
    for (const r of document.querySelectorAll<HTMLInputElement>('input[name=speed]')) {
      r.addEventListener('change', () => {
        if (r.checked) this.setSpeed(Number(r.value));
      });
    }
    const seed = $<HTMLInputElement>('seed');
    seed.addEventListener('change', () => {
      const v = Number(seed.value);
      if (!Number.isInteger(v) || v < 0 || v > 0xffffffff) {
        this.notify(`Seed must be a whole number from 0 to 4294967295, not '${seed.value}'`, 'error');
        seed.value = String(this.doc.scene.seed);
        return;
      }
      this.doc.setSeed(v);
    });
    const slam = $<HTMLSelectElement>('slam');
    slam.addEventListener('change', () => {
      this.settings = { ...this.settings, slam: slam.value as RunSettings['slam'] };
      this.sceneChanged('edit');
    });
    const planner = $<HTMLSelectElement>('planner');
    planner.addEventListener('change', () => {
      this.settings = { ...this.settings, planner: planner.value as RunSettings['planner'] };
      this.sceneChanged('edit');
    });
    const ln = $<HTMLSelectElement>('lidar-noise');
    ln.addEventListener('change', () => this.doc.update((s) => void (s.noise.lidar.model = ln.value as Scene['noise']['lidar']['model'])));
    const on = $<HTMLSelectElement>('odom-noise');
    on.addEventListener('change', () => this.doc.update((s) => void (s.noise.odometry.model = on.value as Scene['noise']['odometry']['model'])));
  }

  private buildLayerPanel(): void {
    const host = $('layers');
    for (const l of this.layers.list()) {
      const label = document.createElement('label');
      const cb = document.createElement('input');
      cb.type = 'checkbox';
      cb.checked = this.layers.isOn(l.id);
      cb.dataset.layer = l.id;
      cb.addEventListener('change', () => this.layers.set(l.id, cb.checked));
      label.append(cb, l.label);
      host.appendChild(label);
    }
    this.layers.onChange((id, on) => {
      const cb = host.querySelector<HTMLInputElement>(`input[data-layer="${id}"]`);
      if (cb) cb.checked = on;
    });
  }

  private buildFiles(): void {
    const imp = $<HTMLInputElement>('import-scene');
    imp.addEventListener('change', async () => {
      const f = imp.files?.[0];
      imp.value = '';
      if (f) this.importSceneText(await f.text(), f.name);
    });
    $('export-scene').addEventListener('click', () => {
      const s = this.doc.scene;
      const name = (s.name || 'scene').toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-|-$/g, '') || 'scene';
      download(`${name}.json`, serializeScene(s), 'application/json');
    });
    $('share').addEventListener('click', () => this.share());
    // The export menu closes once an item is chosen, like any menu.
    for (const b of document.querySelectorAll<HTMLButtonElement>('.menu-items button')) {
      b.addEventListener('click', () => b.closest('details')?.removeAttribute('open'));
    }
    $('export-map').addEventListener('click', () => {
      const g = this.run.grid;
      if (!g) return this.notify('No map yet: run the robot or replay a log first', 'warn');
      const { yaml, pgm } = mapYamlPgm(g, 'map');
      download('map.yaml', yaml, 'text/yaml');
      download('map.pgm', pgm as BlobPart, 'image/x-portable-graymap');
      return undefined;
    });
    $('export-png').addEventListener('click', async () => {
      const g = this.run.grid;
      if (!g) return this.notify('No map yet: run the robot or replay a log first', 'warn');
      download('map.png', await mapPng(g), 'image/png');
      return undefined;
    });
    $('export-view').addEventListener('click', () => {
      $<HTMLCanvasElement>('canvas2d').toBlob((b) => b && download('view.png', b, 'image/png'));
    });
    $('export-traj').addEventListener('click', () => {
      if (this.run.times.length === 0) return this.notify('No trajectory yet: run the robot or replay a log first', 'warn');
      download('trajectory.tsv', trajectoryTsv(this.run), 'text/tab-separated-values');
      return undefined;
    });
    const log = $<HTMLInputElement>('open-log');
    log.addEventListener('change', () => {
      const f = log.files?.[0];
      log.value = '';
      if (f) void this.openLog(f);
    });
    $('replay-close').addEventListener('click', () => this.closeReplay());
    $('replay-play').addEventListener('click', () => this.toggleReplayPlayback(this.replayTimer === null));
    const tl = $<HTMLInputElement>('timeline');
    tl.addEventListener('input', () => this.seekReplay(Number(tl.value)));

    // Drag and drop anywhere on the page.
    const hint = $('drop-hint');
    let depth = 0;
    document.addEventListener('dragenter', (e) => {
      if (!e.dataTransfer?.types.includes('Files')) return;
      depth++;
      hint.hidden = false;
    });
    document.addEventListener('dragleave', () => {
      depth = Math.max(0, depth - 1);
      if (depth === 0) hint.hidden = true;
    });
    document.addEventListener('dragover', (e) => e.preventDefault());
    document.addEventListener('drop', async (e) => {
      e.preventDefault();
      depth = 0;
      hint.hidden = true;
      const f = e.dataTransfer?.files?.[0];
      if (!f) return;
      if (/\.json$/i.test(f.name)) this.importSceneText(await f.text(), f.name);
      else void this.openLog(f);
    });
  }

  share(): string {
    const hash = encodeRun({ scene: JSON.parse(serializeScene(this.doc.scene)), settings: { ...this.settings } });
    history.replaceState(null, '', `#${hash}`);
    const url = location.href;
    navigator.clipboard?.writeText(url).then(
      () => this.notify('Link copied: it reloads this scene with its seed and settings', 'info'),
      () => this.notify('The link is in the address bar: it reloads this scene with its seed and settings', 'info'),
    );
    return url;
  }

  // ───────────────────────── log replay ─────────────────────────

  async openLog(file: File): Promise<void> {
    this.stopReplayTimer();
    this.setRunning(false);
    const panel = $('replay');
    panel.hidden = false;
    panel.dataset.state = 'loading';
    $('replay-name').textContent = file.name;
    const bar = $<HTMLProgressElement>('replay-progress');
    bar.value = 0;
    $('replay-phase').textContent = 'Reading 0%';
    $<HTMLInputElement>('timeline').disabled = true;
    $<HTMLButtonElement>('replay-play').disabled = true;
    const data = await file.arrayBuffer();
    this.run.clear();
    this.replay = { name: file.name, scans: 0, duration: 0 };
    this.tools.locked = true;
    this.canvasView.requestDraw();
    this.pilot.send({ type: 'replay-open', name: file.name, data, settings: this.settings }, [data]);
  }

  private seekReplay(index: number): void {
    if (!this.replay) return;
    $<HTMLInputElement>('timeline').value = String(index);
    this.pilot.send({ type: 'replay-seek', index });
    this.updateTimelineLabel();
  }

  private updateTimelineLabel(): void {
    const tl = $<HTMLInputElement>('timeline');
    $('timeline-label').textContent = `scan ${Number(tl.value) + 1} / ${Number(tl.max) + 1}`;
  }

  private toggleReplayPlayback(on: boolean): void {
    this.stopReplayTimer();
    if (!on || !this.replay) return;
    const tl = $<HTMLInputElement>('timeline');
    if (Number(tl.value) >= Number(tl.max)) this.seekReplay(0);
    $('replay-play').textContent = 'Pause replay';
    this.setRunningUi(true);
    // Advance by the chosen speed: 5 scans/s × speed (max: 100 scans/s).
    const rate = this.speed === 0 ? 100 : Math.min(100, 5 * this.speed);
    const perTick = Math.max(1, Math.round(rate / 20));
    this.replayTimer = setInterval(() => {
      const v = Number(tl.value) + perTick;
      if (v >= Number(tl.max)) {
        this.seekReplay(Number(tl.max));
        this.stopReplayTimer();
      } else this.seekReplay(v);
    }, 50);
  }

  private stopReplayTimer(): void {
    if (this.replayTimer) clearInterval(this.replayTimer);
    this.replayTimer = null;
    $('replay-play').textContent = 'Replay';
    if (this.replay) this.setRunningUi(false);
  }

  closeReplay(): void {
    if (!this.replay && $('replay').hidden) return;
    this.stopReplayTimer();
    this.replay = null;
    this.tools.locked = this.runningUi;
    $('replay').hidden = true;
    this.sceneDirty = true;
    this.pushScene();
    this.fitScene();
  }

  // ───────────────────────── 2D / 3D ─────────────────────────

  private buildViews(): void {
    const t2 = $('tab-2d');
    const t3 = $('tab-3d');
    const show = (three: boolean): void => {
      t2.setAttribute('aria-selected', String(!three));
      t3.setAttribute('aria-selected', String(three));
      $('view2d').hidden = three;
      $('view3d').hidden = !three;
      if (three) void this.ensure3d();
      this.view3d?.setActive(three);
      this.canvasView.requestDraw();
    };
    t2.addEventListener('click', () => show(false));
    t3.addEventListener('click', () => show(true));
    const follow = $<HTMLInputElement>('follow');
    follow.addEventListener('change', () => this.view3d?.setFollow(follow.checked));
  }

  private async ensure3d(): Promise<void> {
    if (this.view3d || this.view3dLoading) return;
    this.view3dLoading = true;
    try {
      const mod = await import('./view3d/view3d.js');
      this.view3d = mod.createView3D($('view3d-host'));
      this.view3d.setFollow($<HTMLInputElement>('follow').checked);
      this.view3d.setActive(!$('view3d').hidden);
    } catch (e) {
      $('view3d-host').innerHTML = '';
      const p = document.createElement('p');
      p.className = 'no-webgl';
      p.textContent = `The 3D view could not start: ${(e as Error).message}. The 2D view works as before.`;
      $('view3d-host').appendChild(p);
    } finally {
      this.view3dLoading = false;
    }
  }

  // ───────────────────────── keyboard ─────────────────────────

  private buildKeys(): void {
    $('help').addEventListener('click', () => $<HTMLDialogElement>('help-dialog').showModal());
    document.addEventListener('keydown', (e) => this.keydown(e));
    document.addEventListener('keyup', (e) => this.keyup(e));
    window.addEventListener('blur', () => {
      if (this.held.size) {
        this.held.clear();
        this.pilot.send({ type: 'teleop', cmd: null });
      }
    });
  }

  private keydown(e: KeyboardEvent): void {
    const t = e.target as HTMLElement | null;
    if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA') && (t as HTMLInputElement).type !== 'checkbox' && (t as HTMLInputElement).type !== 'radio') return;
    if ($<HTMLDialogElement>('help-dialog').open) return;
    const mod = e.ctrlKey || e.metaKey;
    const k = e.key;
    if (mod && (k === 'z' || k === 'Z')) {
      e.preventDefault();
      if (e.shiftKey) this.doc.redo();
      else this.doc.undo();
      return;
    }
    if (mod && (k === 'y' || k === 'Y')) {
      e.preventDefault();
      this.doc.redo();
      return;
    }
    if (mod || e.altKey) return;
    if (TELEOP_KEYS.has(k) && (this.runningUi || this.robotLabel) && !this.replay) {
      e.preventDefault();
      if (!this.held.has(k)) {
        this.held.add(k);
        this.pilot.send({ type: 'teleop', cmd: teleopCommand(this.held, this.doc.scene.robot.maxWheelSpeed) });
      }
      return;
    }
    if (this.tools.key(e)) {
      e.preventDefault();
      return;
    }
    switch (k) {
      case ' ':
        e.preventDefault();
        this.setRunning(!this.runningUi);
        return;
      case '.':
        this.step();
        return;
      case 'r':
      case 'R':
        this.resetRun();
        return;
      case '1':
        return this.setSpeed(1);
      case '2':
        return this.setSpeed(4);
      case '3':
        return this.setSpeed(16);
      case '4':
        return this.setSpeed(0);
      case 'f':
      case 'F':
        return this.fitScene();
      case '?':
        $<HTMLDialogElement>('help-dialog').showModal();
        return;
    }
    const tool = TOOLS.find((x) => x.key.toLowerCase() === k.toLowerCase());
    if (tool) this.selectTool(tool.id);
  }

  private keyup(e: KeyboardEvent): void {
    if (!this.held.delete(e.key)) return;
    this.pilot.send({ type: 'teleop', cmd: this.held.size ? teleopCommand(this.held, this.doc.scene.robot.maxWheelSpeed) : null });
  }

  // ───────────────────────── robot link ─────────────────────────

  notify(message: string, level: 'info' | 'warn' | 'error'): void {
    toast(this.toasts, message, level);
  }

  robotHost(): RobotUiHost {
    return {
      container: $('robot-slot'),
      scene: () => this.doc.scene,
      useRobot: (port: MessagePort, params: RobotParams, label: string) => {
        this.closeReplay();
        this.robotLabel = label;
        this.run.clear();
        this.started = true;
        this.pilot.send({ type: 'robot', port, params, label }, [port]);
        this.notify(`Driving ${label}`, 'info');
      },
      useSimulator: () => {
        if (!this.robotLabel) return;
        this.robotLabel = null;
        this.pilot.send({ type: 'simulator' });
        this.sceneDirty = true;
        this.pushScene();
        this.setRunningUi(false);
      },
      notify: (m, level) => this.notify(m, level),
    };
  }

  /** Mounts the robot link UI (src/ui/robot/index.ts) when that module exists in this build. */
  private mountRobotUi(): void {
    const mods = import.meta.glob<{ mountRobotUi?: (host: RobotUiHost) => void }>('./robot/index.ts');
    const load = mods['./robot/index.ts'];
    if (!load) return;
    // Whatever goes wrong there (a browser without some API), the rest of the app works.
    load()
      .then((m) => m.mountRobotUi?.(this.robotHost()))
      .catch((e: unknown) => this.notify(`The robot connection is unavailable: ${(e as Error).message}`, 'warn'));
  }
}
