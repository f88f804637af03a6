/**
 * Builds the scene of a ROS map off the page's thread: tracing a large map's walls and
 * picking its start and goal take seconds (4000 × 4000 cells: ~3.5 s), and the page must
 * stay responsive meanwhile. One worker per import; the page ends it after the answer.
 */
import { importMapFiles, type MapImport } from './map-import.js';

self.onmessage = async (e: MessageEvent<{ files: File[] }>) => {
  let result: MapImport;
  try {
    result = await importMapFiles(e.data.files);
  } catch (err) {
    result = { ok: false, message: `The map could not be imported: ${(err as Error).message}` };
  }
  (self as unknown as Worker).postMessage(result);
};
