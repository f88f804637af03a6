/**
 * Autosave of the scene being edited to localStorage, debounced so a drag does not write
 * on every mouse move. Storage may be missing or full (private windows): then it is off, quietly,
 * because the user can still export the scene.
 */
export const AUTOSAVE_KEY = 'rumbo.autosave.v1';
/** 400 ms: after the user stops editing, before they could close the tab. */
export const AUTOSAVE_DELAY_MS = 400;

export class Autosave {
  private timer: ReturnType<typeof setTimeout> | null = null;

  constructor(private readonly storage: Storage | null) {}

  load(): string | null {
    try {
      return this.storage?.getItem(AUTOSAVE_KEY) ?? null;
    } catch {
      return null;
    }
  }

  schedule(text: () => string): void {
    if (!this.storage) return;
    if (this.timer) clearTimeout(this.timer);
    this.timer = setTimeout(() => {
      this.timer = null;
      this.saveNow(text());
    }, AUTOSAVE_DELAY_MS);
  }

  saveNow(text: string): void {
    try {
      this.storage?.setItem(AUTOSAVE_KEY, text);
    } catch {
      // Full or disabled storage: nothing to do, export still works.
    }
  }

  clear(): void {
    try {
      this.storage?.removeItem(AUTOSAVE_KEY);
    } catch {
      // ignore
    }
  }
}
