import { MAX_SCENE_FILE_BYTES } from '../../core/limits.js';
import { download } from '../share/download.js';
import { readTextFile } from '../shell/file-read.js';
import { MAP_IMAGE_NAME, MAP_YAML_NAME } from '../shell/map-files.js';
import type { ExportFile, Exporter } from '../share/exporters.js';
import { byId } from './dom.js';

/** What the Files group and a drop on the page ask of the app. */
export interface FilesActions {
  importScene(text: string, source: string): void;
  /** A ROS map: its YAML and its PGM among `files`. */
  importMap(files: File[]): void;
  openLog(file: File): void;
  /** The edited scene as a file. */
  sceneFile(): ExportFile;
  share(): void;
  notify(message: string, level: 'info' | 'warn' | 'error'): void;
}

/** What a file given to the page is, by its name: a scene (.json), part of a ROS map (.yaml, .yml, .pgm) or, otherwise, a CARMEN log. */
export function fileKind(name: string): 'scene' | 'map' | 'log' {
  if (/\.json$/i.test(name)) return 'scene';
  if (MAP_YAML_NAME.test(name) || MAP_IMAGE_NAME.test(name)) return 'map';
  return 'log';
}

export type DropAction = { kind: 'scene' | 'log'; index: number } | { kind: 'map' } | { kind: 'none' } | { kind: 'error'; message: string };

/** What dropping these files does: one scene or one log, or a map's files together (its YAML and PGM). */
export function dropAction(names: readonly string[]): DropAction {
  if (names.length === 0) return { kind: 'none' };
  const kinds = names.map(fileKind);
  if (kinds.every((k) => k === 'map')) return { kind: 'map' };
  if (names.length === 1) return { kind: kinds[0] as 'scene' | 'log', index: 0 };
  return { kind: 'error', message: `Drop one scene or one log, or a map's .yaml and .pgm together (got ${names.length} files: ${names.join(', ')})` };
}

/** An export still busy after this long [ms] says so. */
const SLOW_EXPORT_MS = 500;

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
    const map = byId<HTMLInputElement>('import-map');
    map.addEventListener('change', () => {
      const files = [...(map.files ?? [])];
      map.value = '';
      if (files.length > 0) actions.importMap(files);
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
    const menu = items.closest('details');
    if (menu) {
      // Like any menu: Esc closes it (focus back on its button), and so does a click elsewhere.
      menu.addEventListener('keydown', (e) => {
        if (e.key !== 'Escape' || !menu.open) return;
        e.preventDefault();
        menu.open = false;
        menu.querySelector('summary')?.focus();
      });
      document.addEventListener('pointerdown', (e) => {
        if (menu.open && !menu.contains(e.target as Node)) menu.open = false;
      });
    }
    for (const x of exporters) {
      const b = document.createElement('button');
      b.type = 'button';
      b.id = x.id;
      b.textContent = x.label;
      b.addEventListener('click', async () => {
        // The menu closes once an item is chosen, like any menu, and the focus goes back to its button.
        const menu = b.closest('details');
        menu?.removeAttribute('open');
        menu?.querySelector('summary')?.focus();
        // A long export (a big session MCAP takes seconds) says it is on its way.
        const slow = setTimeout(() => this.actions.notify(`${x.label}: writing the file…`, 'info'), SLOW_EXPORT_MS);
        const r = await Promise.resolve(x.files()).finally(() => clearTimeout(slow));
        if (typeof r === 'string') this.actions.notify(r, 'warn');
        else if (Array.isArray(r)) save(r);
        else {
          save(r.files);
          this.actions.notify(r.note, r.level);
        }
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
      const files = [...(e.dataTransfer?.files ?? [])];
      const a = dropAction(files.map((f) => f.name));
      if (a.kind === 'error') this.actions.notify(a.message, 'error');
      else if (a.kind === 'map') this.actions.importMap(files);
      else if (a.kind === 'scene') await this.importSceneFile(files[a.index]!);
      else if (a.kind === 'log') this.actions.openLog(files[a.index]!);
    });
  }
}
