/**
 * Where the shared data lives (datasets, thesis, the Arduino SAM core): `../shared` next to
 * the repository, as in every worktree and on CI, unless RUMBO_SHARED_DIR names another folder.
 * The one place tests and benchmarks find it, so no path to it is written anywhere else.
 */
import { existsSync } from 'node:fs';
import { isAbsolute, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

/** The repository root (this file is bench/lib/shared-data.ts). */
export const REPO_ROOT = resolve(fileURLToPath(new URL('.', import.meta.url)), '..', '..');

/** The shared folder: $RUMBO_SHARED_DIR (as e2e/fixtures.ts reads it; relative to the repository root if relative), else <repo>/../shared. */
export function sharedDir(env: NodeJS.ProcessEnv = process.env): string {
  const v = env.RUMBO_SHARED_DIR;
  if (v) return isAbsolute(v) ? v : resolve(REPO_ROOT, v);
  return resolve(REPO_ROOT, '..', 'shared');
}

/** A file under the shared folder's datasets/, e.g. datasetPath('aces-corrected.log.gz'). */
export function datasetPath(file: string, env: NodeJS.ProcessEnv = process.env): string {
  return join(sharedDir(env), 'datasets', file);
}

/** Throws one clear line when a shared file is missing (a fresh clone without ../shared). */
export function requireShared(path: string): string {
  if (!existsSync(path)) throw new Error(`${path}: shared data not found (put the shared folder at ../shared next to the repository, or set RUMBO_SHARED_DIR)`);
  return path;
}
