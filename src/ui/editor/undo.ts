/**
 * Snapshot undo/redo. Scenes are small (hundreds of walls at most), so whole snapshots are
 * simpler and safer than inverse operations: every state the user saw can come back exactly.
 */
export interface UndoStackOptions {
  /** Oldest snapshots are dropped beyond this many undo steps. */
  limit?: number;
}

/** DEFAULT_UNDO_LIMIT: 200 steps is more than a drawing session needs and costs < 1 MB. */
export const DEFAULT_UNDO_LIMIT = 200;

export class UndoStack<T> {
  private past: T[] = [];
  private future: T[] = [];
  private readonly limit: number;

  constructor(private current: T, options: UndoStackOptions = {}) {
    this.limit = options.limit ?? DEFAULT_UNDO_LIMIT;
  }

  get value(): T {
    return this.current;
  }

  /** A new state after an edit: it becomes current, the old one goes on the undo stack, redo is cleared. */
  push(next: T): void {
    this.past.push(this.current);
    if (this.past.length > this.limit) this.past.shift();
    this.current = next;
    this.future = [];
  }

  /** Replaces the current state without an undo step (previews while dragging). */
  replace(next: T): void {
    this.current = next;
  }

  /** Forgets the history and starts from `state` (loading a file or a preset is itself undoable through push). */
  reset(state: T): void {
    this.past = [];
    this.future = [];
    this.current = state;
  }

  canUndo(): boolean {
    return this.past.length > 0;
  }

  canRedo(): boolean {
    return this.future.length > 0;
  }

  undo(): T | undefined {
    const prev = this.past.pop();
    if (prev === undefined) return undefined;
    this.future.push(this.current);
    this.current = prev;
    return prev;
  }

  redo(): T | undefined {
    const next = this.future.pop();
    if (next === undefined) return undefined;
    this.past.push(this.current);
    this.current = next;
    return next;
  }
}
