import { describe, expect, it } from 'vitest';
import { UndoStack } from '../../src/ui/editor/undo.js';

describe('UndoStack', () => {
  it('undoes and redoes in order, and a new edit clears redo', () => {
    const u = new UndoStack(0);
    u.push(1);
    u.push(2);
    expect(u.undo()).toBe(1);
    expect(u.undo()).toBe(0);
    expect(u.undo()).toBeUndefined();
    expect(u.value).toBe(0);
    expect(u.redo()).toBe(1);
    u.push(5);
    expect(u.canRedo()).toBe(false);
    expect(u.redo()).toBeUndefined();
    expect(u.value).toBe(5);
    expect(u.undo()).toBe(1);
  });

  it('drops the oldest steps beyond its limit', () => {
    const u = new UndoStack(0, { limit: 3 });
    for (let i = 1; i <= 10; i++) u.push(i);
    let n = 0;
    while (u.undo() !== undefined) n++;
    expect(n).toBe(3);
    expect(u.value).toBe(7);
  });

  it('replace changes the present without an undo step', () => {
    const u = new UndoStack('a');
    u.replace('b');
    expect(u.canUndo()).toBe(false);
    expect(u.value).toBe('b');
  });
});
