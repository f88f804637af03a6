import type { Wall } from '../editor/scene-doc.js';
import { parseTypedWall, WALL_FIELDS, type WallField } from '../editor/typed-wall.js';
import { byId, setText } from './dom.js';

/** What the Type a wall form asks of the app. */
export interface WallFormActions {
  /** Adds the wall as one undo step. */
  addWall(wall: Wall): void;
  /** Whether the scene may be edited now (not while the robot runs or a log is shown). */
  canEdit(): boolean;
  notify(message: string, level: 'warn'): void;
}

const fmt = (v: number): string => String(Math.round(v * 1000) / 1000);

/**
 * The Type a wall dialog: x1 y1 x2 y2 in metres, checked with a message at the field at
 * fault. Add keeps it open with the next wall starting where this one ended, so a room is
 * typed corner after corner; Done or Esc closes it.
 */
export class WallForm {
  private readonly dialog = byId<HTMLDialogElement>('wall-dialog');
  private readonly form = byId<HTMLFormElement>('wall-form');
  private readonly error = byId('wall-error');
  private readonly added = byId('wall-added');
  private readonly inputs: Record<WallField, HTMLInputElement>;

  constructor(private readonly actions: WallFormActions) {
    this.inputs = Object.fromEntries(WALL_FIELDS.map((f) => [f, byId<HTMLInputElement>(`wall-${f}`)])) as Record<WallField, HTMLInputElement>;
    byId('type-wall').addEventListener('click', () => this.open());
    byId('wall-done').addEventListener('click', () => this.dialog.close());
    this.form.addEventListener('submit', (e) => {
      e.preventDefault();
      this.submit();
    });
    for (const input of Object.values(this.inputs)) input.addEventListener('input', () => this.clearError());
  }

  open(): void {
    if (!this.actions.canEdit()) return this.actions.notify('The scene cannot be edited now: pause the run (or close the log) first', 'warn');
    this.clearError();
    setText(this.added, '');
    if (!this.dialog.open) this.dialog.showModal();
    (this.inputs.x1.value === '' ? this.inputs.x1 : this.inputs.x2).focus();
  }

  private submit(): void {
    if (!this.actions.canEdit()) return this.showError('x1', 'The scene cannot be edited now: pause the run first');
    const values = Object.fromEntries(WALL_FIELDS.map((f) => [f, this.inputs[f].value])) as Record<WallField, string>;
    const r = parseTypedWall(values);
    if (!r.ok) return this.showError(r.field, r.message);
    this.actions.addWall(r.wall);
    const [x1, y1, x2, y2] = r.wall;
    setText(this.added, `Added a wall from (${fmt(x1)}, ${fmt(y1)}) to (${fmt(x2)}, ${fmt(y2)}) m. The next starts at its end.`);
    this.inputs.x1.value = fmt(x2);
    this.inputs.y1.value = fmt(y2);
    this.inputs.x2.value = '';
    this.inputs.y2.value = '';
    this.inputs.x2.focus();
  }

  private showError(field: WallField, message: string): void {
    this.clearError();
    setText(this.error, message);
    this.inputs[field].setAttribute('aria-invalid', 'true');
    this.inputs[field].focus();
  }

  private clearError(): void {
    setText(this.error, '');
    for (const input of Object.values(this.inputs)) input.removeAttribute('aria-invalid');
  }
}
