import type { Scene } from '../../scene/types.js';

/** One validation problem: where (a JSON path like `walls[3][2]`) and what. */
export interface SceneError {
  path: string;
  message: string;
}

export type SceneResult = { ok: true; scene: Scene } | { ok: false; errors: SceneError[] };

export function formatSceneError(e: SceneError): string {
  return e.path ? `${e.path}: ${e.message}` : e.message;
}
