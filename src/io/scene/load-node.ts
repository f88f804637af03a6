/**
 * Node-only: a scene from a CLI argument that is either a preset name or a file path.
 * Kept apart from the pure parser so the browser bundle never imports node:fs.
 */
import { MAX_SCENE_FILE_BYTES } from '../../core/limits.js';
import { FileReadError, readBoundedFile } from '../files/node.js';
import { getPreset, isPresetName, PRESET_NAMES } from '../../scene/presets.js';
import type { Scene } from '../../scene/types.js';
import { formatSceneError } from './errors.js';
import { parseScene } from './parse.js';

/** A scene that could not be loaded; the message names the file and says what and where. */
export class SceneLoadError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'SceneLoadError';
  }
}

/**
 * Loads `arg` as a preset (seed-floor, office, maze) or a rumbo-scene JSON file. Throws
 * SceneLoadError with one line such as `my.json: walls[3][2]: expected a number`.
 */
export function loadSceneArg(arg: string): { scene: Scene; source: string } {
  if (isPresetName(arg)) return { scene: getPreset(arg)!, source: arg };
  let text: string;
  try {
    text = readBoundedFile(arg, MAX_SCENE_FILE_BYTES, 'a scene file').toString('utf8');
  } catch (e) {
    if (!(e instanceof FileReadError)) throw e;
    const hint = /: (no such file|is a directory)$/.test(e.message) ? ` (and not a preset: ${PRESET_NAMES.join(', ')})` : '';
    throw new SceneLoadError(`${e.message}${hint}`);
  }
  const r = parseScene(text);
  if (!r.ok) {
    // One line: the first few problems, then how many more.
    const shown = r.errors.slice(0, 3).map(formatSceneError).join('; ');
    const more = r.errors.length > 3 ? ` (and ${r.errors.length - 3} more)` : '';
    throw new SceneLoadError(`${arg}: ${shown}${more}`);
  }
  return { scene: r.scene, source: arg };
}
