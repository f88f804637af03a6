import { describe, expect, it } from 'vitest';
import { TOOLS } from '../../src/ui/editor/tools.js';
import { eventKey, SHORTCUTS } from '../../src/ui/panels/shortcuts.js';
import { editorKeyAction, nudgeStep, steppedWall } from '../../src/ui/editor/editor-keys.js';
import { TELEOP_KEYS } from '../../src/ui/shell/teleop-keys.js';
import { controlTakesKeys, keyCommand, type KeyPress } from '../../src/ui/shell/keymap.js';

const press = (key: string, mods: Partial<KeyPress> = {}): KeyPress => ({ key, ctrlKey: false, metaKey: false, altKey: false, shiftKey: false, ...mods });

describe('keyboard shortcuts', () => {
  it('leave to a focused control the keys it takes: all typed keys in text-like controls, Space and Enter on buttons, arrows on radios, ranges and tabs', () => {
    const input = (type: string) => ({ tagName: 'INPUT', type });
    // What one types into takes every key, the app's Ctrl+Z included (it undoes the typing).
    for (const c of [input('number'), input('text'), input('search'), { tagName: 'SELECT', type: 'select-one' }, { tagName: 'TEXTAREA', type: 'textarea' }, { tagName: 'DIV', isContentEditable: true }]) {
      for (const k of [' ', 'r', '1', 'Enter', 'ArrowLeft', 'Delete', 'z']) expect(controlTakesKeys(c, k), `${c.tagName} ${k}`).toBe(true);
    }
    // A focused button: Space and Enter press it (never Play/Pause); other keys stay shortcuts.
    for (const c of [{ tagName: 'BUTTON' }, { tagName: 'SUMMARY' }, input('file'), input('submit'), { tagName: 'A', href: 'https://example.org/' }]) {
      expect(controlTakesKeys(c, ' ')).toBe(true);
      expect(controlTakesKeys(c, 'Enter')).toBe(true);
      for (const k of ['r', '.', '1', 'ArrowUp', 'Delete']) expect(controlTakesKeys(c, k), `${c.tagName} ${k}`).toBe(false);
    }
    expect(controlTakesKeys({ tagName: 'A' }, 'Enter')).toBe(false);
    expect(controlTakesKeys(input('checkbox'), ' ')).toBe(true);
    expect(controlTakesKeys(input('checkbox'), 'r')).toBe(false);
    expect(controlTakesKeys(input('checkbox'), 'ArrowLeft')).toBe(false);
    for (const k of [' ', 'ArrowLeft', 'ArrowDown']) expect(controlTakesKeys(input('radio'), k)).toBe(true);
    expect(controlTakesKeys(input('radio'), '2')).toBe(false);
    for (const k of ['ArrowRight', 'Home', 'End', 'PageUp']) expect(controlTakesKeys(input('range'), k)).toBe(true);
    expect(controlTakesKeys(input('range'), ' ')).toBe(false);
    const tab = { tagName: 'BUTTON', role: 'tab' };
    for (const k of [' ', 'Enter', 'ArrowLeft', 'ArrowRight']) expect(controlTakesKeys(tab, k)).toBe(true);
    expect(controlTakesKeys(tab, 'f')).toBe(false);
    // Escape always reaches the app; nothing focused, or the canvas, takes no key.
    for (const c of [input('text'), { tagName: 'BUTTON' }, { tagName: 'SELECT' }]) expect(controlTakesKeys(c, 'Escape')).toBe(false);
    expect(controlTakesKeys({ tagName: 'CANVAS' }, ' ')).toBe(false);
    expect(controlTakesKeys({ tagName: 'BODY' }, 'ArrowUp')).toBe(false);
    expect(controlTakesKeys(null, ' ')).toBe(false);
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
    expect(keyCommand(press('a', { ctrlKey: true }))).toEqual({ command: { kind: 'select-all' }, preventDefault: true });
    expect(keyCommand(press('+', { shiftKey: true }))?.command).toEqual({ kind: 'zoom', factor: 1.25 });
    expect(keyCommand(press('-'))?.command).toEqual({ kind: 'zoom', factor: 0.8 });
    expect(keyCommand(press('T', { shiftKey: true }))?.command).toEqual({ kind: 'type-wall' });
    // The browser's own Ctrl/Alt keys, driving keys and the editor's keys are not shortcuts.
    for (const p of [press('r', { ctrlKey: true }), press('1', { altKey: true }), press('w'), press('ArrowUp'), press('Escape'), press('Delete'), press('Enter'), press('['), press('q')]) {
      expect(keyCommand(p), p.key).toBeNull();
    }
  });

  it('the help dialog lists every key the shortcuts obey, and every key it lists does what it says', () => {
    const listed = new Set(SHORTCUTS.flatMap((s) => s.keys));
    const shown = (k: string): string => (k === ' ' ? 'Space' : k.toUpperCase());
    for (let c = 32; c < 127; c++) {
      const k = String.fromCharCode(c);
      if (keyCommand(press(k))) expect(listed.has(shown(k)), `help lists '${k}'`).toBe(true);
      for (const tool of TOOLS) if (editorKeyAction(press(k), tool.id)) expect(listed.has(shown(k)), `help lists editor key '${k}'`).toBe(true);
    }
    for (const s of SHORTCUTS) {
      for (const k of s.keys) {
        const [mod, name] = k.startsWith('Ctrl+Shift+') ? [{ ctrlKey: true, shiftKey: true }, k.slice(11)] : k.startsWith('Ctrl+') ? [{ ctrlKey: true }, k.slice(5)] : [{}, k];
        const p = press(eventKey(name), mod);
        if (s.by === 'app') expect(keyCommand(p), `'${k}' is an app shortcut`).not.toBeNull();
        // Q / E belong to the Start pose tool; the rest to every tool.
        if (s.by === 'editor') expect(editorKeyAction(p, 'start'), `'${k}' is an editor key`).not.toBeNull();
        if (s.by === 'drive') expect(TELEOP_KEYS.has(p.key.toLowerCase()), `'${k}' drives`).toBe(true);
      }
    }
    for (const t of TOOLS) expect(listed.has(t.key), t.id).toBe(true);
  });
});

describe('the editor\'s keys', () => {
  it('arrows move by the snap step (Shift: 10×), Q and E turn only with the Start pose tool, [ and ] step through the walls', () => {
    expect(editorKeyAction(press('ArrowUp'), 'select')).toEqual({ kind: 'arrow', dx: 0, dy: 1, big: false, repeat: false });
    expect(editorKeyAction({ ...press('ArrowLeft', { shiftKey: true }), repeat: true }, 'goal')).toEqual({ kind: 'arrow', dx: -1, dy: 0, big: true, repeat: true });
    expect(editorKeyAction(press('q'), 'start')).toEqual({ kind: 'turn', dir: 1, big: false, repeat: false });
    expect(editorKeyAction(press('E', { shiftKey: true }), 'start')).toEqual({ kind: 'turn', dir: -1, big: true, repeat: false });
    expect(editorKeyAction(press('q'), 'select')).toBeNull();
    expect(editorKeyAction(press('ArrowUp', { ctrlKey: true }), 'select')).toBeNull();
    expect(nudgeStep(0.1, false)).toBeCloseTo(0.1, 12);
    expect(nudgeStep(0.1, true)).toBeCloseTo(1, 12);
    expect(nudgeStep(0, false)).toBe(0.01);
    expect(steppedWall(0, new Set(), 1)).toBeNull();
    expect(steppedWall(5, new Set(), 1)).toBe(0);
    expect(steppedWall(5, new Set(), -1)).toBe(4);
    expect(steppedWall(5, new Set([1, 3]), 1)).toBe(4);
    expect(steppedWall(5, new Set([4]), 1)).toBe(0);
    expect(steppedWall(5, new Set([0, 2]), -1)).toBe(4);
  });
});
