/**
 * Autosave of the scene being edited to localStorage, debounced so a drag does not write
 * on every mouse move. Storage may be missing, full or refused (private windows, quota, a
 * browser setting): the first failure is reported through `onError` (once, until a save works
 * again), because the user then has to export the scene to keep it.
 */
export const AUTOSAVE_KEY = 'rumbo.autosave.v1';
/** 400 ms: after the user stops editing, before they could close the tab. */
export const AUTOSAVE_DELAY_MS = 400;

function why(e: unknown): string {
  const err = e as { name?: string; message?: string };
  return err.name === 'QuotaExceededError' ? 'the browser storage is full' : (err.message || err.name || 'storage refused');
}

export class Autosave {
  private timer: ReturnType<typeof setTimeout> | null = null;
  private failing = false;

  constructor(
    private readonly storage: Storage | null,
    private readonly onError: (message: string) => void = () => undefined,
  ) {}

  private failed(action: string, e: unknown): void {
    if (this.failing) return;
    this.failing = true;
    this.onError(`Autosave could not ${action} (${why(e)}): edits are not kept across reloads; export the scene to keep it`);
  }

  load(): string | null {
    try {
      return this.storage?.getItem(AUTOSAVE_KEY) ?? null;
    } catch (e) {
      this.failed('read the saved scene', e);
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
      this.failing = false;
    } catch (e) {
      this.failed('save the scene', e);
    }
  }

  clear(): void {
    try {
      this.storage?.removeItem(AUTOSAVE_KEY);
    } catch (e) {
      this.failed('clear the damaged saved scene', e);
    }
  }
}
