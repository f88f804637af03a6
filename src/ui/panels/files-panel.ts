import { MAX_SCENE_FILE_BYTES } from '../../core/limits.js';
import { download } from '../share/download.js';
import { readTextFile } from '../shell/file-read.js';
import type { ExportFile, Exporter } from '../share/exporters.js';
import { byId } from './dom.js';

/** What the Files group and a drop on the page ask of the app. */
export interface FilesActions {
  importScene(text: string, source: string): void;
  openLog(file: File): void;
  /** The edited scene as a file. */
  sceneFile(): ExportFile;
  share(): void;
  notify(message: string, level: 'warn'): void;
}

/** What a file given to the page is, by its name: a scene (.json) or, otherwise, a CARMEN log. */
export function fileKind(name: string): 'scene' | 'log' {
  return /\.json$/i.test(name) ? 'scene' : 'log';
}

function save(files: readonly ExportFile[]): void {
  for (const f of files) download(f.name, f.data, f.type);
}

/**
 * Import / Export scene, Share link, the Export menu (one button per exporter), Open log, and
 * files dropped anywhere on the page.
 */
export class FilesPanel {
  constructor(
    private readonly actions: FilesActions,
    exporters: readonly Exporter[],
  ) {
    const imp = byId<HTMLInputElement>('import-scene');
    imp.addEventListener('change', async () => {
      const f = imp.files?.[0];
      imp.value = '';
      if (f) await this.importSceneFile(f);
    });
    byId('export-scene').addEventListener('click', () => save([actions.sceneFile()]));
    byId('share').addEventListener('click', () => actions.share());
    this.buildExportMenu(exporters);
    const log = byId<HTMLInputElement>('open-log');
    log.addEventListener('change', () => {
      const f = log.files?.[0];
      log.value = '';
      if (f) actions.openLog(f);
    });
    this.listenForDrops();
  }

  /** A scene file, its size checked before it is read (a dropped video is refused, not loaded into memory). */
  private async importSceneFile(f: File): Promise<void> {
    const r = await readTextFile(f, MAX_SCENE_FILE_BYTES, 'a scene file');
    if (r.ok) this.actions.importScene(r.value, f.name);
    else this.actions.notify(r.message, 'warn');
  }

  private buildExportMenu(exporters: readonly Exporter[]): void {
    const items = byId('export-items');
    for (const x of exporters) {
      const b = document.createElement('button');
      b.type = 'button';
      b.id = x.id;
      b.textContent = x.label;
      b.addEventListener('click', async () => {
        // The menu closes once an item is chosen, like any menu.
        b.closest('details')?.removeAttribute('open');
        const r = await x.files();
        if (typeof r === 'string') this.actions.notify(r, 'warn');
        else save(r);
      });
      items.appendChild(b);
    }
  }

  /** Drag and drop anywhere on the page, with a hint while a file is over it. */
  private listenForDrops(): void {
    const hint = byId('drop-hint');
    let depth = 0;
    document.addEventListener('dragenter', (e) => {
      if (!e.dataTransfer?.types.includes('Files')) return;
      depth++;
      hint.hidden = false;
    });
    document.addEventListener('dragleave', () => {
      depth = Math.max(0, depth - 1);
      if (depth === 0) hint.hidden = true;
    });
    document.addEventListener('dragover', (e) => e.preventDefault());
    document.addEventListener('drop', async (e) => {
      e.preventDefault();
      depth = 0;
      hint.hidden = true;
      const f = e.dataTransfer?.files?.[0];
      if (!f) return;
      if (fileKind(f.name) === 'scene') await this.importSceneFile(f);
      else this.actions.openLog(f);
    });
  }
}
