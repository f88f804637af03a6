/**
 * The app's keyboard shortcuts as data, without the DOM: which key press means which command,
 * and which keys a focused control keeps (the one place that decides it). The keyboard panel (panels/keyboard.ts) asks
 * these in order: a control that takes the key, then the app's commands, then manual
 * driving, then the editor's own keys (Esc, Enter, Delete in editor/tools.ts). The help
 * dialog lists the same keys (panels/shortcuts.ts; a test keeps the two in step).
 */
import { TOOLS, type ToolName } from '../editor/tools.js';

export type Command =
  | { kind: 'undo' }
  | { kind: 'redo' }
  | { kind: 'play-pause' }
  | { kind: 'step' }
  | { kind: 'reset' }
  /** Simulated seconds per wall second, 0 = as fast as possible. */
  | { kind: 'speed'; speed: number }
  | { kind: 'fit' }
  /** Zoom the view about its centre by this factor. */
  | { kind: 'zoom'; factor: number }
  | { kind: 'select-all' }
  /** Open the Type a wall form. */
  | { kind: 'type-wall' }
  | { kind: 'help' }
  | { kind: 'tool'; tool: ToolName };

/** The commands the app carries out (help is the keyboard panel's own). */
export type AppCommand = Exclude<Command, { kind: 'help' }>;

/** What a shortcut needs of a key event (KeyboardEvent has it; tests pass plain objects). */
export interface KeyPress {
  key: string;
  ctrlKey: boolean;
  metaKey: boolean;
  altKey: boolean;
  shiftKey: boolean;
}

/** The speed keys 1–4: 1×, 4×, 16×, as fast as possible. */
export const SPEED_KEYS: Readonly<Record<string, number>> = Object.freeze({ '1': 1, '2': 4, '3': 16, '4': 0 });

/** One zoom key press scales the view by this factor (in) or its inverse (out). */
export const ZOOM_KEY_FACTOR = 1.25;

/** Keys without modifiers (both cases where a letter). */
const PLAIN: Readonly<Record<string, Command>> = Object.freeze({
  ' ': { kind: 'play-pause' },
  '.': { kind: 'step' },
  r: { kind: 'reset' },
  f: { kind: 'fit' },
  '+': { kind: 'zoom', factor: ZOOM_KEY_FACTOR },
  // '=' is '+' without Shift on many layouts.
  '=': { kind: 'zoom', factor: ZOOM_KEY_FACTOR },
  '-': { kind: 'zoom', factor: 1 / ZOOM_KEY_FACTOR },
  t: { kind: 'type-wall' },
  '?': { kind: 'help' },
  ...Object.fromEntries(Object.entries(SPEED_KEYS).map(([k, speed]) => [k, { kind: 'speed', speed } as Command])),
  ...Object.fromEntries(TOOLS.map((t) => [t.key.toLowerCase(), { kind: 'tool', tool: t.id } as Command])),
});

/** What `controlTakesKeys` needs of the focused element (an Element has it; tests pass plain objects). */
export interface FocusedControl {
  tagName?: string;
  type?: string;
  isContentEditable?: boolean;
  /** The element's role attribute, when it has one. */
  role?: string | null;
  /** For links: whether it has an href (a link without one is not focusable by itself). */
  href?: string;
}

/** Keys that press a button (and a summary, a link) or toggle a checkbox. */
const PRESS_KEYS = new Set([' ', 'Enter']);
/** Keys that move a range's thumb, a radio group's choice or a tab list's tab. */
const MOVE_KEYS = new Set(['ArrowLeft', 'ArrowRight', 'ArrowUp', 'ArrowDown', 'Home', 'End', 'PageUp', 'PageDown']);
/** Inputs that take keys as a button does (press keys only). */
const BUTTON_INPUTS = new Set(['button', 'submit', 'reset', 'file', 'image', 'color']);

/**
 * Whether the focused `target` takes `key` itself, so no shortcut may have it: every key for
 * what one types into (text and number inputs, selects, text areas, editable content), the
 * keys that mean something to the rest (Space and Enter press a button, Space toggles a
 * checkbox, arrows move a radio group, a range or the tabs). Escape always goes to the app
 * (it cancels the editor's polyline or selection; dialogs close themselves on it first).
 */
export function controlTakesKeys(target: FocusedControl | null, key: string): boolean {
  if (!target || key === 'Escape') return false;
  if (target.isContentEditable) return true;
  const tag = target.tagName?.toUpperCase();
  if (tag === 'TEXTAREA' || tag === 'SELECT') return true;
  if (target.role === 'tab') return PRESS_KEYS.has(key) || MOVE_KEYS.has(key);
  if (tag === 'BUTTON' || tag === 'SUMMARY' || (tag === 'A' && target.href)) return PRESS_KEYS.has(key);
  if (tag !== 'INPUT') return false;
  const type = (target.type ?? 'text').toLowerCase();
  if (type === 'checkbox') return key === ' ';
  if (type === 'radio') return key === ' ' || MOVE_KEYS.has(key);
  if (type === 'range') return MOVE_KEYS.has(key);
  if (BUTTON_INPUTS.has(type)) return PRESS_KEYS.has(key);
  // Text, number, search, email, date…: everything typed is theirs, Ctrl+Z included.
  return true;
}

/**
 * The command a key press means, or null. `preventDefault`: the key would also do something
 * in the browser (Space scrolls, Ctrl+Z undoes in the page).
 */
export function keyCommand(e: KeyPress): { command: Command; preventDefault: boolean } | null {
  const mod = e.ctrlKey || e.metaKey;
  const k = e.key.length === 1 ? e.key.toLowerCase() : e.key;
  if (mod && k === 'z') return { command: { kind: e.shiftKey ? 'redo' : 'undo' }, preventDefault: true };
  if (mod && k === 'y') return { command: { kind: 'redo' }, preventDefault: true };
  if (mod && !e.shiftKey && !e.altKey && k === 'a') return { command: { kind: 'select-all' }, preventDefault: true };
  if (mod || e.altKey) return null;
  const command = PLAIN[k];
  return command ? { command, preventDefault: k === ' ' } : null;
}
