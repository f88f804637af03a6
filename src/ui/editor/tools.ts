import type { Point2 } from '../../core/pose.js';
import type { EditorOverlay } from '../layers/draw-context.js';
import { BIG_TURN_RAD, editorKeyAction, nudgeStep, PAN_STEP_PX, steppedWall, TURN_STEP_RAD, type ToolName } from './editor-keys.js';
import { pickWall, wallsInBox } from './hit-test.js';
import type { SceneDoc, Wall } from './scene-doc.js';
import { snapPoint } from './snap.js';
import type { ViewTransform } from '../frames/view-transform.js';

export type { ToolName } from './editor-keys.js';

export const TOOLS: { id: ToolName; label: string; key: string; hint: string }[] = [
  { id: 'select', label: 'Select', key: 'V', hint: 'click a wall to select it, drag to move it, drag empty space to pan, Shift-drag to box-select' },
  { id: 'wall', label: 'Draw walls', key: 'L', hint: 'drag for one wall, or click corners for a polyline (double-click, Enter or a click on its first corner ends it)' },
  { id: 'start', label: 'Start pose', key: 'P', hint: 'click to place the start, drag to set its heading' },
  { id: 'goal', label: 'Goal', key: 'G', hint: 'click to place the goal' },
  { id: 'measure', label: 'Measure', key: 'M', hint: 'click two points to measure their distance in metres' },
];

/** Pixels: end points within this snap; a press that moves less than this is a click. */
export const SNAP_PX = 10;
export const CLICK_PX = 5;
/** Two snapped points closer than this [m] are the same corner (rounding aside). */
const SAME_POINT_M = 1e-9;
/**
 * Wheel zoom: the scale changes by exp(−delta × rate). One mouse-wheel line (deltaMode 1) zooms
 * by about 5 %, as do ~33 px of a touchpad's pixel deltas, so both feel alike.
 */
export const ZOOM_PER_LINE = 0.05;
export const ZOOM_PER_PX = 0.0015;

type Drag =
  | { kind: 'pan'; lastX: number; lastY: number }
  | { kind: 'wall'; from: Point2; sx: number; sy: number; moved: boolean; inPoly: boolean }
  | { kind: 'move'; from: Point2; indices: number[]; moved: boolean }
  | { kind: 'box'; from: Point2 }
  | { kind: 'start'; at: Point2 }
  | { kind: 'goal' }
  | { kind: 'marker-start'; from: Point2 }
  | { kind: 'marker-goal' };

export interface ToolCallbacks {
  redraw(): void;
  /** A distance was measured [m]. */
  measured(metres: number): void;
  /** Status line text (what the tool does now). */
  status(text: string): void;
}

/**
 * Turns pointer and key events on the 2D canvas into SceneDoc edits. Holds only interaction
 * state (the polyline being drawn, the drag); the scene lives in SceneDoc.
 */
export class EditorTools {
  tool: ToolName = 'wall';
  /** Grid snap step [m], 0 = off. */
  gridM = 0.1;
  /** While a run is in progress editing is locked except pan/zoom/measure. */
  locked = false;
  readonly overlay: EditorOverlay = { polyline: [], cursor: null, snapKind: 'none', measure: [], box: null, startPreview: null };
  private drag: Drag | null = null;

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly view: ViewTransform,
    private readonly doc: SceneDoc,
    private readonly cb: ToolCallbacks,
  ) {
    canvas.addEventListener('pointerdown', (e) => this.down(e));
    canvas.addEventListener('pointermove', (e) => this.move(e));
    canvas.addEventListener('pointerup', (e) => this.up(e));
    canvas.addEventListener('pointercancel', () => this.cancelDrag());
    canvas.addEventListener('pointerleave', () => {
      this.overlay.cursor = null;
      this.cb.redraw();
    });
    canvas.addEventListener('dblclick', (e) => {
      e.preventDefault();
      if (this.tool === 'wall') this.finishPolyline();
    });
    canvas.addEventListener('contextmenu', (e) => e.preventDefault());
    canvas.addEventListener(
      'wheel',
      (e) => {
        e.preventDefault();
        const f = Math.exp(-e.deltaY * (e.deltaMode === 1 ? ZOOM_PER_LINE : ZOOM_PER_PX));
        this.view.zoomAt(e.offsetX, e.offsetY, f);
        this.cb.redraw();
      },
      { passive: false },
    );
  }

  setTool(t: ToolName): void {
    this.finishPolyline();
    this.tool = t;
    this.overlay.measure = [];
    this.canvas.dataset.tool = t;
    this.canvas.style.cursor = t === 'select' ? 'default' : 'crosshair';
    this.cb.status(TOOLS.find((x) => x.id === t)!.hint);
    this.cb.redraw();
  }

  private editable(): boolean {
    return !this.locked;
  }

  private snap(raw: Point2, shift: boolean, anchor?: Point2): { point: Point2; kind: string } {
    return snapPoint(raw, {
      gridM: this.gridM,
      walls: this.doc.scene.walls,
      points: this.overlay.polyline,
      endRadiusM: SNAP_PX / this.view.scale,
      axisLock: shift,
      anchor,
    });
  }

  private anchor(): Point2 | undefined {
    if (this.overlay.polyline.length > 0) return this.overlay.polyline[this.overlay.polyline.length - 1];
    if (this.drag?.kind === 'wall') return this.drag.from;
    return undefined;
  }

  private down(e: PointerEvent): void {
    this.canvas.focus();
    this.canvas.setPointerCapture?.(e.pointerId);
    const raw = this.view.toWorld(e.offsetX, e.offsetY);
    if (e.button === 1 || e.button === 2) {
      this.drag = { kind: 'pan', lastX: e.offsetX, lastY: e.offsetY };
      return;
    }
    if (e.button !== 0) return;
    const tool = this.editable() ? this.tool : this.tool === 'measure' ? 'measure' : 'select';
    switch (tool) {
      case 'wall': {
        const s = this.snap(raw, e.shiftKey, this.anchor());
        this.drag = { kind: 'wall', from: s.point, sx: e.offsetX, sy: e.offsetY, moved: false, inPoly: this.overlay.polyline.length > 0 };
        break;
      }
      case 'select': {
        const tol = SNAP_PX / this.view.scale;
        const sc = this.doc.scene;
        if (this.editable() && Math.hypot(raw.x - sc.goal.x, raw.y - sc.goal.y) <= tol) {
          this.drag = { kind: 'marker-goal' };
          break;
        }
        if (this.editable() && Math.hypot(raw.x - sc.start.x, raw.y - sc.start.y) <= tol) {
          this.drag = { kind: 'marker-start', from: raw };
          break;
        }
        const hit = pickWall(sc.walls, raw, tol);
        if (hit >= 0 && this.editable()) {
          if (e.shiftKey) this.doc.select([hit], true);
          else if (!this.doc.selection.has(hit)) this.doc.select([hit]);
          this.drag = { kind: 'move', from: raw, indices: [...this.doc.selection], moved: false };
        } else if (e.shiftKey && this.editable()) {
          this.drag = { kind: 'box', from: raw };
        } else {
          if (this.doc.selection.size > 0) this.doc.select([]);
          this.drag = { kind: 'pan', lastX: e.offsetX, lastY: e.offsetY };
        }
        break;
      }
      case 'start': {
        const s = this.snap(raw, false);
        this.drag = { kind: 'start', at: s.point };
        this.overlay.startPreview = { x: s.point.x, y: s.point.y, theta: this.doc.scene.start.theta };
        break;
      }
      case 'goal':
        this.drag = { kind: 'goal' };
        break;
      case 'measure': {
        const s = this.snap(raw, e.shiftKey, this.overlay.measure.length === 1 ? this.overlay.measure[0] : undefined);
        if (this.overlay.measure.length !== 1) this.overlay.measure = [s.point];
        else {
          this.overlay.measure.push(s.point);
          const [a, b] = this.overlay.measure as [Point2, Point2];
          this.cb.measured(Math.hypot(b.x - a.x, b.y - a.y));
        }
        break;
      }
    }
    this.cb.redraw();
  }

  private move(e: PointerEvent): void {
    const raw = this.view.toWorld(e.offsetX, e.offsetY);
    const d = this.drag;
    if (d?.kind === 'pan') {
      this.view.panBy(e.offsetX - d.lastX, e.offsetY - d.lastY);
      d.lastX = e.offsetX;
      d.lastY = e.offsetY;
      this.cb.redraw();
      return;
    }
    const s = this.snap(raw, e.shiftKey, this.tool === 'measure' ? this.overlay.measure[0] : this.anchor());
    this.overlay.cursor = this.tool === 'select' ? null : s.point;
    this.overlay.snapKind = s.kind;
    if (d?.kind === 'wall') {
      if (Math.hypot(e.offsetX - d.sx, e.offsetY - d.sy) > CLICK_PX) d.moved = true;
      if (d.moved && !d.inPoly && this.overlay.polyline.length === 0) this.overlay.polyline = [d.from];
    } else if (d?.kind === 'move') {
      const dx = this.gridM > 0 ? Math.round((raw.x - d.from.x) / this.gridM) * this.gridM : raw.x - d.from.x;
      const dy = this.gridM > 0 ? Math.round((raw.y - d.from.y) / this.gridM) * this.gridM : raw.y - d.from.y;
      if (dx !== 0 || dy !== 0) d.moved = true;
      if (d.moved) this.doc.previewMove(d.indices, dx, dy);
    } else if (d?.kind === 'box') {
      this.overlay.box = [d.from, raw];
    } else if (d?.kind === 'start') {
      const dx = raw.x - d.at.x;
      const dy = raw.y - d.at.y;
      if (Math.hypot(dx, dy) * this.view.scale > CLICK_PX) this.overlay.startPreview = { x: d.at.x, y: d.at.y, theta: Math.atan2(dy, dx) };
    } else if (d?.kind === 'marker-goal') {
      this.doc.preview((sc) => {
        sc.goal = { x: s.point.x, y: s.point.y };
      });
    } else if (d?.kind === 'marker-start') {
      this.doc.preview((sc) => {
        sc.start = { ...sc.start, x: s.point.x, y: s.point.y };
      });
    }
    this.cb.redraw();
  }

  private up(e: PointerEvent): void {
    const d = this.drag;
    this.drag = null;
    if (!d) return;
    const raw = this.view.toWorld(e.offsetX, e.offsetY);
    switch (d.kind) {
      case 'wall': {
        const s = this.snap(raw, e.shiftKey, this.anchor() ?? d.from);
        if (d.moved && !d.inPoly) {
          // Click-drag: one wall.
          this.overlay.polyline = [];
          this.doc.addWalls([[d.from.x, d.from.y, s.point.x, s.point.y]]);
        } else if (d.inPoly) {
          const p = d.moved ? s.point : d.from;
          const first = this.overlay.polyline[0]!;
          this.overlay.polyline.push(p);
          // A click on the first corner (snapped onto it) closes the room: three corners and
          // the first again make the smallest room.
          if (this.overlay.polyline.length >= 4 && Math.hypot(p.x - first.x, p.y - first.y) < SAME_POINT_M) this.finishPolyline();
        } else {
          this.overlay.polyline = [d.from];
        }
        break;
      }
      case 'move':
        if (d.moved) this.doc.commitPreview();
        break;
      case 'box':
        this.doc.select(wallsInBox(this.doc.scene.walls, d.from, raw), e.shiftKey);
        this.overlay.box = null;
        break;
      case 'start': {
        const p = this.overlay.startPreview;
        this.overlay.startPreview = null;
        if (p) this.doc.setStart(p);
        break;
      }
      case 'goal': {
        const s = this.snap(raw, false);
        this.doc.setGoal(s.point);
        break;
      }
      case 'marker-goal':
      case 'marker-start':
        this.doc.commitPreview();
        break;
      case 'pan':
        break;
    }
    this.cb.redraw();
  }

  private cancelDrag(): void {
    if (this.drag?.kind === 'move' || this.drag?.kind === 'marker-goal' || this.drag?.kind === 'marker-start') this.doc.cancelPreview();
    this.drag = null;
    this.overlay.box = null;
    this.overlay.startPreview = null;
    this.cb.redraw();
  }

  /** Commits the polyline being drawn (each consecutive pair of corners is a wall), as one undo step. */
  finishPolyline(): void {
    const p = this.overlay.polyline;
    this.overlay.polyline = [];
    if (p.length < 2) {
      this.cb.redraw();
      return;
    }
    const walls: Wall[] = [];
    for (let i = 1; i < p.length; i++) walls.push([p[i - 1]!.x, p[i - 1]!.y, p[i]!.x, p[i]!.y]);
    this.doc.addWalls(walls);
    this.cb.redraw();
  }

  /** Keys that belong to the tools (editor-keys.ts says which); returns true when handled. */
  key(e: KeyboardEvent): boolean {
    const a = editorKeyAction(e, this.tool);
    if (!a) return false;
    switch (a.kind) {
      case 'cancel':
        if (this.overlay.polyline.length > 0) this.overlay.polyline = [];
        else if (this.overlay.measure.length > 0) this.overlay.measure = [];
        else if (this.doc.selection.size > 0) this.doc.select([]);
        this.cancelDrag();
        return true;
      case 'finish':
        if (this.overlay.polyline.length === 0) return false;
        this.finishPolyline();
        return true;
      case 'delete':
        if (this.doc.selection.size === 0 || !this.editable()) return false;
        this.doc.deleteSelection();
        this.cb.redraw();
        return true;
      case 'select-step': {
        const i = steppedWall(this.doc.scene.walls.length, this.doc.selection, a.dir);
        if (i === null) return false;
        this.doc.select([i]);
        const w = this.doc.scene.walls[i]!;
        this.cb.status(`Wall ${i + 1} of ${this.doc.scene.walls.length} selected: (${f2(w[0])}, ${f2(w[1])}) → (${f2(w[2])}, ${f2(w[3])}) m`);
        this.cb.redraw();
        return true;
      }
      case 'turn': {
        if (!this.editable()) return false;
        this.doc.moveStart(0, 0, a.dir * (a.big ? BIG_TURN_RAD : TURN_STEP_RAD), a.repeat);
        this.announceStart();
        return true;
      }
      case 'arrow':
        return this.arrow(a.dx, a.dy, a.big, a.repeat);
    }
  }

  /** Selects every wall (Ctrl+A). */
  selectAll(): void {
    this.doc.select(this.doc.scene.walls.map((_, i) => i));
    this.cb.status(`${this.doc.selection.size} walls selected`);
    this.cb.redraw();
  }

  /** An arrow key: moves the start or the goal (their tools), or the selected walls; with nothing to move, pans. */
  private arrow(sx: number, sy: number, big: boolean, repeat: boolean): boolean {
    const step = nudgeStep(this.gridM, big);
    const dx = sx * step;
    const dy = sy * step;
    const moves = this.tool === 'start' || this.tool === 'goal' || this.doc.selection.size > 0;
    if (moves && this.editable()) {
      if (this.tool === 'start') {
        this.doc.moveStart(dx, dy, 0, repeat);
        this.announceStart();
      } else if (this.tool === 'goal') {
        this.doc.moveGoal(dx, dy, repeat);
        const g = this.doc.scene.goal;
        this.cb.status(`Goal at (${f2(g.x)}, ${f2(g.y)}) m`);
      } else {
        const n = this.doc.selection.size;
        this.doc.moveWalls(this.doc.selection, dx, dy, repeat);
        this.cb.status(`Moved ${n} wall${n === 1 ? '' : 's'} by (${f2(dx)}, ${f2(dy)}) m`);
      }
      this.cb.redraw();
      return true;
    }
    // The view moves the other way to show what lies in the arrow's direction.
    const px = PAN_STEP_PX * (big ? BIG_STEP_PAN : 1);
    this.view.panBy(-sx * px, sy * px);
    this.cb.redraw();
    return true;
  }

  private announceStart(): void {
    const s = this.doc.scene.start;
    this.cb.status(`Start at (${f2(s.x)}, ${f2(s.y)}) m, heading ${Math.round((s.theta * 180) / Math.PI)}°`);
    this.cb.redraw();
  }
}

/** Shift-arrows pan this many steps at once. */
const BIG_STEP_PAN = 5;

function f2(v: number): string {
  return (Math.abs(v) < 0.005 ? 0 : v).toFixed(2);
}
