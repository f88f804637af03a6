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
  /** What the last edit was, when a held key may continue it (keyboard moves). */
  private lastMove: string | null = null;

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

  /**
   * One undo step; `move` names a keyboard move so a held key continues it: with `continuing`
   * and the same name as the last edit, the step is extended instead of a new one pushed.
   */
  private edit(mutate: (s: Scene) => void, move: { name: string; continuing: boolean } | null = null): void {
    const next = cloneScene(this.dragBase ?? this.scene);
    mutate(next);
    if (this.dragBase) {
      this.stack.replace(this.dragBase);
      this.dragBase = null;
    }
    if (move?.continuing && move.name === this.lastMove && this.stack.canUndo()) this.stack.replace(next);
    else this.stack.push(next);
    this.lastMove = move?.name ?? null;
    this.emit('edit');
  }

  /** Replaces the whole scene (file, preset, URL) as one undoable step. */
  load(scene: Scene, undoable = true): void {
    this.selection.clear();
    this.dragBase = null;
    this.lastMove = null;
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

  /**
   * Moves walls by (dx, dy) [m] (arrow keys). One undo step per press; `continuing` (a held
   * key's repeats) extends the step of the same move.
   */
  moveWalls(indices: Iterable<number>, dx: number, dy: number, continuing = false): void {
    const list = [...indices].sort((a, b) => a - b);
    if (list.length === 0) return;
    this.edit((s) => shiftWalls(s, list, dx, dy), { name: `walls:${list.join(',')}`, continuing });
  }

  /** Moves the start by (dx, dy) [m] and turns it by dtheta [rad] (keyboard); like moveWalls for undo. */
  moveStart(dx: number, dy: number, dtheta: number, continuing = false): void {
    this.edit(
      (s) => {
        const t = s.start.theta + dtheta;
        s.start = { x: s.start.x + dx, y: s.start.y + dy, theta: Math.atan2(Math.sin(t), Math.cos(t)) };
      },
      { name: 'start', continuing },
    );
  }

  /** Moves the goal by (dx, dy) [m] (keyboard); like moveWalls for undo. */
  moveGoal(dx: number, dy: number, continuing = false): void {
    this.edit(
      (s) => {
        s.goal = { x: s.goal.x + dx, y: s.goal.y + dy };
      },
      { name: 'goal', continuing },
    );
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
    this.lastMove = null;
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
    this.preview((s) => shiftWalls(s, indices, dx, dy));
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
    this.lastMove = null;
    if (!this.stack.undo()) return false;
    this.selection.clear();
    this.emit('undo');
    return true;
  }

  redo(): boolean {
    this.lastMove = null;
    if (!this.stack.redo()) return false;
    this.selection.clear();
    this.emit('redo');
    return true;
  }
}

function shiftWalls(s: Scene, indices: readonly number[], dx: number, dy: number): void {
  for (const i of indices) {
    const w = s.walls[i];
    if (!w) continue;
    w[0] += dx;
    w[1] += dy;
    w[2] += dx;
    w[3] += dy;
  }
}
