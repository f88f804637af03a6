/**
 * The app's keyboard shortcuts as data, without the DOM: which key press means which command,
 * and which focused controls keep their keys. The keyboard panel (panels/keyboard.ts) asks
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

/** Keys without modifiers (both cases where a letter). */
const PLAIN: Readonly<Record<string, Command>> = Object.freeze({
  ' ': { kind: 'play-pause' },
  '.': { kind: 'step' },
  r: { kind: 'reset' },
  f: { kind: 'fit' },
  '?': { kind: 'help' },
  ...Object.fromEntries(Object.entries(SPEED_KEYS).map(([k, speed]) => [k, { kind: 'speed', speed } as Command])),
  ...Object.fromEntries(TOOLS.map((t) => [t.key.toLowerCase(), { kind: 'tool', tool: t.id } as Command])),
});

/**
 * A focused element that takes typed keys itself: text, number and file inputs, selects and
 * text areas. Checkboxes and radios do not, so shortcuts still work after clicking a layer.
 */
export function controlTakesKeys(target: { tagName?: string; type?: string } | null): boolean {
  if (!target || (target.tagName !== 'INPUT' && target.tagName !== 'SELECT' && target.tagName !== 'TEXTAREA')) return false;
  return target.type !== 'checkbox' && target.type !== 'radio';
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
  if (mod || e.altKey) return null;
  const command = PLAIN[k];
  return command ? { command, preventDefault: k === ' ' } : null;
}
