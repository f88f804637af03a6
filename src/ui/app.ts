/**
 * The app shell: builds the state (the scene document, the run, the Pilot worker, the view)
 * and the panels, and wires them. Each panel owns its DOM and asks for what it needs through
 * its own small actions interface; the run logic is the DOM-free Session (shell/session.ts),
 * scene sources are shell/scene-source.ts, shortcuts shell/keymap.ts.
 */
import { IDENTITY_POSE, type Pose2 } from '../core/pose.js';
import type { Scene } from '../scene/types.js';
import { CanvasView } from './canvas-view.js';
import { SceneDoc, type DocChange } from './editor/scene-doc.js';
import { EditorTools, type ToolName } from './editor/tools.js';
import { ViewTransform } from './frames/view-transform.js';
import { createLayerRegistry } from './layers/index.js';
import type { DrawContext } from './layers/draw-context.js';
import { byId } from './panels/dom.js';
import { ErrorChart } from './panels/error-chart.js';
import { FilesPanel } from './panels/files-panel.js';
import { Keyboard } from './panels/keyboard.js';
import { LayerPanel } from './panels/layer-panel.js';
import { MetricsPanel } from './panels/metrics-panel.js';
import { OutcomeBadge, outcomeText, replayText } from './panels/outcome-badge.js';
import { ReplayBarPanel } from './panels/replay-bar.js';
import { RunPanel } from './panels/run-panel.js';
import { StatusBar } from './panels/status-bar.js';
import { toast } from './panels/toast.js';
import { Toolbar } from './panels/toolbar.js';
import { WallForm } from './panels/wall-form.js';
import { ViewTabs } from './panels/view-tabs.js';
import type { RobotUiHost } from './robot/host.js';
import { PilotClient } from './run/pilot-client.js';
import { RunState } from './run/run-state.js';
import { Autosave } from './share/autosave.js';
import { exporters } from './share/exporters.js';
import type { AppCommand } from './shell/keymap.js';
import { autosaveText, fitBox, initialScene, presetChoices, presetScene, readSceneFile, replayScene, sceneFile, shareLink } from './shell/scene-source.js';
import { importMapInWorker } from './shell/map-import-client.js';
import { Session, type Level } from './shell/session.js';

/** The metrics, chart and outcome badge refresh this often [ms]: five times a second reads calmly and costs little. */
export const PANEL_PERIOD_MS = 200;

function localStorageOrNull(): Storage | null {
  try {
    return window.localStorage;
  } catch {
    return null;
  }
}

export class App {
  readonly view = new ViewTransform();
  readonly doc: SceneDoc;
  readonly tools: EditorTools;
  readonly layers = createLayerRegistry();
  readonly run = new RunState();
  readonly pilot = new PilotClient();
  readonly session: Session;
  readonly canvasView: CanvasView;
  private readonly autosave = new Autosave(localStorageOrNull(), (m) => this.notify(m, 'warn'));
  private readonly toasts = byId('toasts');
  private readonly outcome = new OutcomeBadge(byId('outcome'));
  private readonly canvas = byId<HTMLCanvasElement>('canvas2d');
  private readonly metrics = new MetricsPanel(byId('metrics'));
  private readonly chart = new ErrorChart(byId<HTMLCanvasElement>('chart'));
  private readonly status = new StatusBar();
  private readonly toolbar: Toolbar;
  private readonly runPanel: RunPanel;
  private readonly replayBar: ReplayBarPanel;
  private readonly views: ViewTabs;
  private readonly wallForm: WallForm;
  private lastPanelUpdate = 0;
  private drawnRunVersion = -1;
  private replaySceneCache: { base: Scene; scene: Scene } | null = null;

  constructor() {
    const start = initialScene(location.hash, this.autosave.load());
    if (start.clearAutosave) this.autosave.clear();
    if (start.problem) queueMicrotask(() => this.notify(start.problem!, 'error'));
    this.doc = new SceneDoc(start.scene);
    this.session = new Session(this.run, this.pilot, {
      scene: () => this.doc.scene,
      notify: (m, level) => this.notify(m, level),
      changed: () => this.sessionChanged(),
      cleared: () => {
        this.chart.invalidate();
        this.canvasView.requestDraw();
      },
      fit: () => this.fitScene(),
    }, start.settings);
    // A CPU-rastered canvas: vector drawing this simple is faster on the CPU than through a software GL (SwiftShader, VMs).
    const ctx = this.canvas.getContext('2d', { willReadFrequently: true });
    if (!ctx) throw new Error('this browser cannot draw on a 2D canvas');
    this.canvasView = new CanvasView(this.canvas, this.view, this.layers, () => this.drawContext(ctx));
    this.tools = new EditorTools(this.canvas, this.view, this.doc, {
      redraw: () => this.canvasView.requestDraw(),
      measured: (m) => this.status.showMeasured(m),
      status: (t) => this.status.showHint(t),
    });
    this.canvas.addEventListener('pointermove', (e) => this.status.showCursor(this.view.toWorld(e.offsetX, e.offsetY)));

    this.toolbar = this.buildToolbar();
    this.runPanel = this.buildRunPanel();
    this.replayBar = new ReplayBarPanel({
      seek: (i) => this.session.seek(i),
      toggleReplay: () => this.session.playReplay(!this.session.replayPlaying),
      closeReplay: () => this.session.closeReplay(),
    });
    new LayerPanel(this.layers);
    this.buildFiles();
    this.views = new ViewTabs(() => this.canvasView.requestDraw());
    this.wallForm = new WallForm({
      addWall: (w) => this.doc.addWalls([w]),
      canEdit: () => !this.session.editLocked,
      notify: (m, level) => this.notify(m, level),
    });
    new Keyboard({
      command: (c) => this.command(c),
      editorKey: (e) => this.tools.key(e),
      canTeleop: () => this.session.canTeleop,
      maxWheelSpeed: () => this.doc.scene.robot.maxWheelSpeed,
      teleop: (cmd) => this.session.teleop(cmd),
    });

    this.doc.onChange((why) => this.sceneChanged(why));
    this.pilot.on((m) => this.session.fromWorker(m));
    this.canvasView.onFrame(() => this.frame());
    this.selectTool('wall');
    this.syncEditState();
    this.runPanel.showScene(this.doc.scene, this.session.settings);
    requestAnimationFrame(() => this.fitScene());
    this.mountRobotUi();
  }

  // ───────────────────────── panels ─────────────────────────

  private buildToolbar(): Toolbar {
    return new Toolbar(
      {
        selectTool: (t) => this.selectTool(t),
        setSnap: (step) => (this.tools.gridM = step),
        undo: () => this.doc.undo(),
        redo: () => this.doc.redo(),
        deleteSelection: () => this.doc.deleteSelection(),
        clearWalls: () => {
          if (this.doc.scene.walls.length) this.doc.deleteWalls(this.doc.scene.walls.map((_, i) => i));
        },
        loadPreset: (id) => this.loadPreset(id),
      },
      presetChoices(),
    );
  }

  private buildRunPanel(): RunPanel {
    return new RunPanel({
      playPause: () => this.session.setRunning(!this.session.running),
      step: () => this.session.step(),
      reset: () => this.session.resetRun(),
      setSpeed: (s) => this.session.setSpeed(s),
      setSeed: (seed) => this.doc.setSeed(seed),
      setSettings: (s) => {
        this.session.setSettings(s);
        this.sceneChanged('edit');
      },
      setNoise: (n) =>
        this.doc.update((s) => {
          if (n.lidar) s.noise.lidar.model = n.lidar;
          if (n.odometry) s.noise.odometry.model = n.odometry;
        }),
      notify: (m, level) => this.notify(m, level),
    });
  }

  private buildFiles(): void {
    const list = exporters({
      run: this.run,
      mapToWorld: () => this.mapToWorld(),
      viewPng: () => new Promise((resolve) => this.canvas.toBlob(resolve)),
      mcap: () => this.session.exportMcap(),
    });
    new FilesPanel(
      {
        importScene: (text, source) => this.importSceneText(text, source),
        importMap: (files) => void this.importMap(files),
        openLog: (f) => void this.session.openLog(f),
        sceneFile: () => {
          const f = sceneFile(this.doc.scene);
          return { name: f.name, data: f.text, type: 'application/json' };
        },
        share: () => this.share(),
        notify: (m, level) => this.notify(m, level),
      },
      list,
    );
  }

  selectTool(t: ToolName): void {
    this.tools.setTool(t);
    this.toolbar.showTool(t);
  }

  /** A keyboard shortcut. */
  private command(c: AppCommand): void {
    switch (c.kind) {
      case 'undo':
        return void this.doc.undo();
      case 'redo':
        return void this.doc.redo();
      case 'play-pause':
        return this.session.setRunning(!this.session.running);
      case 'step':
        return this.session.step();
      case 'reset':
        return this.session.resetRun();
      case 'speed':
        return this.session.setSpeed(c.speed);
      case 'fit':
        return this.fitScene();
      case 'zoom':
        this.view.zoomAt(this.canvas.clientWidth / 2, this.canvas.clientHeight / 2, c.factor);
        return this.canvasView.requestDraw();
      case 'select-all':
        return this.tools.selectAll();
      case 'type-wall':
        return this.wallForm.open();
      case 'tool':
        return this.selectTool(c.tool);
    }
  }

  // ───────────────────────── scene ─────────────────────────

  /** Loads scene JSON text from a file or a drop; on any problem the current scene stays. */
  importSceneText(text: string, source: string): boolean {
    return this.loadImported(readSceneFile(text, source));
  }

  /** A ROS map (YAML + PGM) becomes the scene, built in a worker; on any problem the current scene stays. */
  async importMap(files: File[]): Promise<boolean> {
    return this.loadImported(await importMapInWorker(files));
  }

  /** An imported scene replaces the edited one (one undo step), or its reason is shown and nothing changes. */
  private loadImported(r: { ok: true; scene: Scene; message: string } | { ok: false; message: string }): boolean {
    if (!r.ok) {
      this.notify(r.message, 'error');
      return false;
    }
    this.session.closeReplay();
    this.doc.load(r.scene);
    this.fitScene();
    this.notify(r.message, 'info');
    return true;
  }

  loadPreset(name: string): void {
    const s = presetScene(name);
    if (!s) return this.notify(`No preset '${name}'`, 'error');
    this.session.closeReplay();
    this.doc.load(s);
    this.fitScene();
  }

  /** Puts the scene, its seed and the settings in the address bar and copies the link; a scene too large for a link says so and the address bar stays. */
  share(): string | null {
    const link = shareLink(this.doc.scene, this.session.settings);
    if (!link.ok) {
      this.notify(link.message, 'warn');
      return null;
    }
    history.replaceState(null, '', `#${link.hash}`);
    const url = location.href;
    navigator.clipboard?.writeText(url).then(
      () => this.notify('Link copied: it reloads this scene with its seed and settings', 'info'),
      () => this.notify('The link is in the address bar: it reloads this scene with its seed and settings', 'info'),
    );
    return url;
  }

  fitScene(): void {
    const b = fitBox(this.currentScene(), this.session.replay ? this.run.grid : null);
    this.view.fit(b.minX, b.minY, b.maxX, b.maxY);
    this.canvasView.requestDraw();
  }

  /** What the views draw: the edited scene, or an empty world while a log replays. */
  currentScene(): Scene {
    if (!this.session.replay) return this.doc.scene;
    if (this.replaySceneCache?.base !== this.doc.scene) this.replaySceneCache = { base: this.doc.scene, scene: replayScene(this.doc.scene) };
    return this.replaySceneCache.scene;
  }

  /** map frame → world: the scene's start, or the identity for a log (its map frame is the world). */
  mapToWorld(): Pose2 {
    return this.session.replay ? IDENTITY_POSE : this.doc.scene.start;
  }

  private sceneChanged(why: DocChange): void {
    this.canvasView.requestDraw();
    this.syncEditState();
    if (why === 'selection') return;
    this.runPanel.showScene(this.doc.scene, this.session.settings);
    this.session.sceneEdited();
    this.autosave.schedule(() => autosaveText(this.doc.scene, this.session.settings));
  }

  private syncEditState(): void {
    this.toolbar.showEditState({ canUndo: this.doc.canUndo(), canRedo: this.doc.canRedo(), hasSelection: this.doc.selection.size > 0 });
    this.status.showWalls(this.doc.scene.walls.length);
  }

  private sessionChanged(): void {
    this.runPanel.showRunning(this.session.running);
    this.runPanel.showSpeed(this.session.speed);
    this.replayBar.show(this.session.bar);
    this.tools.locked = this.session.editLocked;
  }

  // ───────────────────────── per frame ─────────────────────────

  private frame(): void {
    this.session.pushScene();
    if (this.run.version !== this.drawnRunVersion) {
      this.drawnRunVersion = this.run.version;
      this.canvasView.requestDraw();
    }
    const now = performance.now();
    if (now - this.lastPanelUpdate > PANEL_PERIOD_MS) {
      this.lastPanelUpdate = now;
      this.metrics.update(this.run.metrics, this.canvasView.fps);
      this.chart.draw(this.run.times, this.run.errors);
      const { replay, running, started } = this.session;
      this.outcome.show(replay ? replayText(replay.name, this.session.replayPlaying) : outcomeText(this.run.outcome, running, started));
      this.status.showFps(this.canvasView.fps);
    }
    this.views.update(this.currentScene(), this.run, this.mapToWorld());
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
      replay: this.session.replay !== null,
    };
  }

  // ───────────────────────── messages and the robot link ─────────────────────────

  notify(message: string, level: Level): void {
    toast(this.toasts, message, level);
  }

  robotHost(): RobotUiHost {
    return {
      container: byId('robot-slot'),
      scene: () => this.doc.scene,
      useRobot: (port, params, label) => this.session.useRobot(port, params, label),
      useSimulator: () => this.session.useSimulator(),
      notify: (m, level) => this.notify(m, level),
    };
  }

  /** The robot link UI loads as its own chunk; whatever goes wrong there (a browser without some API), the rest of the app works. */
  private mountRobotUi(): void {
    import('./robot/index.js')
      .then((m) => m.mountRobotUi(this.robotHost()))
      .catch((e: unknown) => this.notify(`The robot connection is unavailable: ${(e as Error).message}`, 'warn'));
  }
}
