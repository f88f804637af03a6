import { TOOLS, type ToolName } from '../editor/tools.js';
import { byId } from './dom.js';

/** What the toolbar's editing controls ask of the app. */
export interface ToolbarActions {
  selectTool(tool: ToolName): void;
  /** Grid snap step [m], 0 = off. */
  setSnap(stepM: number): void;
  undo(): void;
  redo(): void;
  deleteSelection(): void;
  clearWalls(): void;
  loadPreset(id: string): void;
}

/** The state the edit buttons show. */
export interface EditState {
  canUndo: boolean;
  canRedo: boolean;
  hasSelection: boolean;
}

/** The toolbar's tools, snap, edit buttons and preset picker (the Files group is FilesPanel's). */
export class Toolbar {
  private readonly toolButtons: HTMLButtonElement[] = [];
  private readonly undoBtn = byId<HTMLButtonElement>('undo');
  private readonly redoBtn = byId<HTMLButtonElement>('redo');
  private readonly deleteBtn = byId<HTMLButtonElement>('delete');

  constructor(actions: ToolbarActions, presets: readonly { id: string; label: string }[]) {
    const host = byId('tools');
    for (const t of TOOLS) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = t.label;
      b.dataset.tool = t.id;
      b.title = `${t.hint} (${t.key})`;
      b.setAttribute('aria-pressed', 'false');
      b.addEventListener('click', () => actions.selectTool(t.id));
      host.appendChild(b);
      this.toolButtons.push(b);
    }
    const snap = byId<HTMLSelectElement>('snap');
    actions.setSnap(Number(snap.value));
    snap.addEventListener('change', () => actions.setSnap(Number(snap.value)));
    this.undoBtn.addEventListener('click', () => actions.undo());
    this.redoBtn.addEventListener('click', () => actions.redo());
    this.deleteBtn.addEventListener('click', () => actions.deleteSelection());
    byId('clear').addEventListener('click', () => actions.clearWalls());
    const preset = byId<HTMLSelectElement>('preset');
    for (const p of presets) {
      const o = document.createElement('option');
      o.value = p.id;
      o.textContent = p.label;
      preset.appendChild(o);
    }
    byId('load-preset').addEventListener('click', () => actions.loadPreset(preset.value));
  }

  showTool(tool: ToolName): void {
    for (const b of this.toolButtons) b.setAttribute('aria-pressed', String(b.dataset.tool === tool));
  }

  showEditState(s: EditState): void {
    this.undoBtn.disabled = !s.canUndo;
    this.redoBtn.disabled = !s.canRedo;
    this.deleteBtn.disabled = !s.hasSelection;
  }
}
