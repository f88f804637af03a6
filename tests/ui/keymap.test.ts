import { describe, expect, it } from 'vitest';
import { TOOLS } from '../../src/ui/editor/tools.js';
import { SHORTCUTS } from '../../src/ui/panels/shortcuts.js';
import { controlTakesKeys, keyCommand, type KeyPress } from '../../src/ui/shell/keymap.js';

const press = (key: string, mods: Partial<KeyPress> = {}): KeyPress => ({ key, ctrlKey: false, metaKey: false, altKey: false, shiftKey: false, ...mods });

describe('keyboard shortcuts', () => {
  it('leave typed keys to the focused control that takes them, but not to checkboxes and radios', () => {
    expect(controlTakesKeys({ tagName: 'INPUT', type: 'number' })).toBe(true);
    expect(controlTakesKeys({ tagName: 'INPUT', type: 'text' })).toBe(true);
    expect(controlTakesKeys({ tagName: 'SELECT', type: 'select-one' })).toBe(true);
    expect(controlTakesKeys({ tagName: 'TEXTAREA', type: 'textarea' })).toBe(true);
    expect(controlTakesKeys({ tagName: 'INPUT', type: 'checkbox' })).toBe(false);
    expect(controlTakesKeys({ tagName: 'INPUT', type: 'radio' })).toBe(false);
    expect(controlTakesKeys({ tagName: 'CANVAS' })).toBe(false);
    expect(controlTakesKeys(null)).toBe(false);
  });

  it('map keys to commands, in either letter case, and only Space and the edit keys keep the browser out', () => {
    expect(keyCommand(press(' '))).toEqual({ command: { kind: 'play-pause' }, preventDefault: true });
    expect(keyCommand(press('.'))).toEqual({ command: { kind: 'step' }, preventDefault: false });
    expect(keyCommand(press('R'))?.command).toEqual({ kind: 'reset' });
    expect(keyCommand(press('f'))?.command).toEqual({ kind: 'fit' });
    expect(keyCommand(press('?', { shiftKey: true }))?.command).toEqual({ kind: 'help' });
    expect(['1', '2', '3', '4'].map((k) => keyCommand(press(k))?.command)).toEqual([1, 4, 16, 0].map((speed) => ({ kind: 'speed', speed })));
    expect(keyCommand(press('v'))?.command).toEqual({ kind: 'tool', tool: 'select' });
    expect(keyCommand(press('L'))?.command).toEqual({ kind: 'tool', tool: 'wall' });
    expect(keyCommand(press('z', { ctrlKey: true }))).toEqual({ command: { kind: 'undo' }, preventDefault: true });
    expect(keyCommand(press('z', { metaKey: true }))?.command).toEqual({ kind: 'undo' });
    expect(keyCommand(press('Z', { ctrlKey: true, shiftKey: true }))?.command).toEqual({ kind: 'redo' });
    expect(keyCommand(press('y', { ctrlKey: true }))?.command).toEqual({ kind: 'redo' });
    // The browser's own Ctrl/Alt keys, driving keys and the editor's keys are not shortcuts.
    for (const p of [press('r', { ctrlKey: true }), press('1', { altKey: true }), press('w'), press('ArrowUp'), press('Escape'), press('Delete'), press('Enter')]) {
      expect(keyCommand(p), p.key).toBeNull();
    }
  });

  it('the help dialog lists every key the shortcuts obey, and every key it lists for a command works', () => {
    const listed = new Set(SHORTCUTS.flatMap((s) => s.keys));
    const shown = (k: string): string => (k === ' ' ? 'Space' : k.toUpperCase());
    for (let c = 32; c < 127; c++) {
      const k = String.fromCharCode(c);
      if (keyCommand(press(k))) expect(listed.has(shown(k)), `help lists '${k}'`).toBe(true);
    }
    // Keys the help lists that belong to driving (W A S D) and to the editor tools themselves.
    const elsewhere = new Set(['W', 'A', 'S', 'D', 'Shift', 'Enter', 'Esc', 'Delete']);
    for (const k of listed) {
      if (elsewhere.has(k)) continue;
      const [mod, key] = k.startsWith('Ctrl+Shift+') ? [{ ctrlKey: true, shiftKey: true }, k.slice(11)] : k.startsWith('Ctrl+') ? [{ ctrlKey: true }, k.slice(5)] : [{}, k === 'Space' ? ' ' : k];
      expect(keyCommand(press(key, mod)), `'${k}' does something`).not.toBeNull();
    }
    for (const t of TOOLS) expect(listed.has(t.key), t.id).toBe(true);
  });
});
