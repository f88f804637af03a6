import type { Point2, Pose2 } from '../../core/pose.js';
import type { Scene } from '../../scene/types.js';
import { UndoStack } from './undo.js';

export type Wall = [number, number, number, number];

/** Why the scene changed, so listeners can tell edits (reset the run) from selection changes. */
export type DocChange = 'edit' | 'undo' | 'redo' | 'load' | 'selection';

/** A deep copy: snapshots must not share wall arrays with the live scene. */
export function cloneScene(s: Scene): Scene {
  return structuredClone(s);
}

/** Walls shorter than this are dropped: a double-click leaves a zero-length segment otherwise [m]. */
export const MIN_WALL_M = 0.01;

/**
 * The scene being edited, with undo/redo and the selection. No DOM: the editor tools call
 * these operations, the app listens for changes. Each operation is one undo step;
 * `preview` + `commit` make a drag one step however many moves it takes.
 */
export class SceneDoc {
  private stack: UndoStack<Scene>;
  private listeners: ((why: DocChange) => void)[] = [];
  /** Selected wall indices. */
  selection = new Set<number>();
  private dragBase: Scene | null = null;

  constructor(scene: Scene) {
    this.stack = new UndoStack(cloneScene(scene));
  }

  get scene(): Scene {
    return this.stack.value;
  }

  onChange(fn: (why: DocChange) => void): void {
    this.listeners.push(fn);
  }

  private emit(why: DocChange): void {
    for (const fn of this.listeners) fn(why);
  }

  private edit(mutate: (s: Scene) => void): void {
    const next = cloneScene(this.dragBase ?? this.scene);
    mutate(next);
    if (this.dragBase) {
      this.stack.replace(this.dragBase);
      this.dragBase = null;
    }
    this.stack.push(next);
    this.emit('edit');
  }

  /** Replaces the whole scene (file, preset, URL) as one undoable step. */
  load(scene: Scene, undoable = true): void {
    this.selection.clear();
    this.dragBase = null;
    if (undoable) this.stack.push(cloneScene(scene));
    else this.stack.reset(cloneScene(scene));
    this.emit('load');
  }

  addWalls(walls: Wall[]): void {
    const ok = walls.filter((w) => Math.hypot(w[2] - w[0], w[3] - w[1]) >= MIN_WALL_M);
    if (ok.length === 0) return;
    this.edit((s) => s.walls.push(...ok.map((w) => [...w] as Wall)));
  }

  deleteWalls(indices: Iterable<number>): void {
    const drop = new Set(indices);
    if (drop.size === 0) return;
    this.selection.clear();
    this.edit((s) => {
      s.walls = s.walls.filter((_, i) => !drop.has(i));
    });
  }

  deleteSelection(): void {
    this.deleteWalls([...this.selection]);
  }

  setStart(p: Pose2): void {
    this.edit((s) => {
      s.start = { x: p.x, y: p.y, theta: p.theta };
    });
  }

  setGoal(p: Point2): void {
    this.edit((s) => {
      s.goal = { x: p.x, y: p.y };
    });
  }

  setSeed(seed: number): void {
    if (seed === this.scene.seed) return;
    this.edit((s) => {
      s.seed = seed;
    });
  }

  setName(name: string): void {
    this.edit((s) => {
      s.name = name;
    });
  }

  /** Generic edit of any scene field (noise, robot…), one undo step. */
  update(mutate: (s: Scene) => void): void {
    this.edit(mutate);
  }

  /**
   * Shows a modified scene while dragging without an undo step; the next edit (or `commit`)
   * makes the whole drag a single step, `cancelPreview` returns to the state before it.
   */
  preview(mutate: (s: Scene) => void): void {
    if (!this.dragBase) this.dragBase = this.scene;
    const next = cloneScene(this.dragBase);
    mutate(next);
    this.stack.replace(next);
    this.emit('edit');
  }

  commitPreview(): void {
    if (!this.dragBase) return;
    const result = this.scene;
    this.stack.replace(this.dragBase);
    this.dragBase = null;
    this.stack.push(result);
    this.emit('edit');
  }

  cancelPreview(): void {
    if (!this.dragBase) return;
    this.stack.replace(this.dragBase);
    this.dragBase = null;
    this.emit('edit');
  }

  /** Moves walls by (dx, dy) [m] relative to the state when the drag began. */
  previewMove(indices: readonly number[], dx: number, dy: number): void {
    this.preview((s) => {
      for (const i of indices) {
        const w = s.walls[i];
        if (!w) continue;
        w[0] += dx;
        w[1] += dy;
        w[2] += dx;
        w[3] += dy;
      }
    });
  }

  select(indices: Iterable<number>, add = false): void {
    if (!add) this.selection.clear();
    for (const i of indices) this.selection.add(i);
    this.emit('selection');
  }

  canUndo(): boolean {
    return this.stack.canUndo();
  }

  canRedo(): boolean {
    return this.stack.canRedo();
  }

  undo(): boolean {
    this.cancelPreview();
    if (!this.stack.undo()) return false;
    this.selection.clear();
    this.emit('undo');
    return true;
  }

  redo(): boolean {
    if (!this.stack.redo()) return false;
    this.selection.clear();
    this.emit('redo');
    return true;
  }
}
