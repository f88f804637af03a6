import type { MapImport } from './map-import.js';

/** Imports a ROS map (the YAML and its PGM among `files`) in a worker of its own (map-import-worker.ts). */
export function importMapInWorker(files: readonly File[]): Promise<MapImport> {
  return new Promise((resolve) => {
    const worker = new Worker(new URL('./map-import-worker.ts', import.meta.url), { type: 'module', name: 'rumbo-map-import' });
    const done = (r: MapImport): void => {
      worker.terminate();
      resolve(r);
    };
    worker.addEventListener('message', (e: MessageEvent<MapImport>) => done(e.data));
    worker.addEventListener('error', (e) => {
      e.preventDefault();
      done({ ok: false, message: `The map could not be imported: ${e.message || 'the import worker failed (out of memory?)'}` });
    });
    worker.postMessage({ files: [...files] });
  });
}
