import type { DriveCommand } from '../../core/types.js';
import { controlTakesKeys, keyCommand, type AppCommand, type FocusedControl } from '../shell/keymap.js';
import { HeldKeys, TELEOP_KEYS } from '../shell/teleop-keys.js';
import { byId } from './dom.js';
import { fillShortcutTable } from './shortcuts.js';

/** What the keyboard asks of the app. */
export interface KeyboardActions {
  /** A shortcut's command. */
  command(c: AppCommand): void;
  /** The editor's own keys (Esc, Enter, Delete): true when it used the key. */
  editorKey(e: KeyboardEvent): boolean;
  /** Whether W A S D / arrows drive now. */
  canTeleop(): boolean;
  /** Top wheel speed of the robot being driven [m/s]. */
  maxWheelSpeed(): number;
  /** A manual-driving command; null hands control back to the planner. */
  teleop(cmd: DriveCommand | null): void;
}

/** The focused element as controlTakesKeys reads it. */
function focusedControl(t: EventTarget | null): FocusedControl | null {
  if (!(t instanceof HTMLElement)) return null;
  return {
    tagName: t.tagName,
    type: t instanceof HTMLInputElement ? t.type : undefined,
    isContentEditable: t.isContentEditable,
    role: t.getAttribute('role'),
    href: t instanceof HTMLAnchorElement ? t.href : undefined,
  };
}

/** The page's keyboard: shortcuts (shell/keymap.ts), manual driving, and the help dialog (?). */
export class Keyboard {
  private readonly help = byId<HTMLDialogElement>('help-dialog');
  private readonly held = new HeldKeys();

  constructor(private readonly actions: KeyboardActions) {
    fillShortcutTable(byId<HTMLTableElement>('shortcuts'));
    byId('help').addEventListener('click', () => this.showHelp());
    document.addEventListener('keydown', (e) => this.keydown(e));
    document.addEventListener('keyup', (e) => {
      const cmd = this.held.release(e.key, this.actions.maxWheelSpeed());
      if (cmd !== undefined) this.actions.teleop(cmd);
    });
    // Keys held when the page loses focus never see their key-up: stop driving.
    window.addEventListener('blur', () => {
      if (this.held.releaseAll()) this.actions.teleop(null);
    });
  }

  showHelp(): void {
    this.help.showModal();
  }

  private keydown(e: KeyboardEvent): void {
    // A control that took the key, a focused control it belongs to, or a dialog (the page behind it is inert).
    if (e.defaultPrevented || controlTakesKeys(focusedControl(e.target), e.key) || document.querySelector('dialog[open]')) return;
    const c = keyCommand(e);
    if (c) {
      if (c.preventDefault) e.preventDefault();
      if (c.command.kind === 'help') this.showHelp();
      else this.actions.command(c.command);
      return;
    }
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (TELEOP_KEYS.has(e.key) && this.actions.canTeleop()) {
      e.preventDefault();
      const cmd = this.held.press(e.key, this.actions.maxWheelSpeed());
      if (cmd) this.actions.teleop(cmd);
      return;
    }
    if (this.actions.editorKey(e)) e.preventDefault();
  }
}
