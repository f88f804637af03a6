/**
 * Where the edited scene comes from and goes to, without the DOM: the link in the address bar,
 * the autosave, presets, scene files, and the box the view fits. The app passes in what the
 * browser holds (location.hash, the stored text) and shows the messages these return.
 */
import { IDENTITY_POSE } from '../../core/pose.js';
import type { OccupancyGrid } from '../../core/types.js';
import { formatSceneError, parseScene, serializeScene } from '../../io/scene/index.js';
import { getPreset, PRESET_NAMES } from '../../scene/presets.js';
import type { Scene } from '../../scene/types.js';
import { DEFAULT_RUN_SETTINGS, type RunSettings } from '../run/protocol.js';
import { decodeRun, encodeRun } from '../share/url-codec.js';

/** The scene the app opens with when neither a link nor an autosave gives one. */
export const DEFAULT_PRESET = 'seed-floor';

/** A bad scene file lists this many of its errors: the first few say what to fix. */
export const LISTED_SCENE_ERRORS = 4;

/**
 * A scene (or log box) narrower than this [m] gets this much room on either side when the
 * view fits it, so a lone start and goal are not zoomed in to the limit.
 */
export const FIT_PAD_M = 2;

/** Settings that are not part of the scene file, kept in the link and in storage. */
export function readSettings(raw: Record<string, unknown> | undefined): RunSettings {
  const s = { ...DEFAULT_RUN_SETTINGS };
  if (raw?.slam === 'seed' || raw?.slam === 'grid') s.slam = raw.slam;
  if (raw?.planner === 'bug' || raw?.planner === 'grid') s.planner = raw.planner;
  return s;
}

export interface InitialScene {
  scene: Scene;
  settings: RunSettings;
  /** Why the link or the autosave was not used, for the user. */
  problem?: string;
  /** The autosave could not be read: the caller clears it, so it does not fail again at every load. */
  clearAutosave?: boolean;
}

/**
 * The autosaved scene, or why it cannot be opened. It is the app's own state, not a foreign
 * file: a scene left mid-edit (the start on a wall) still opens; what cannot be read at all
 * (damaged JSON, a scene past the limits) is reported and cleared.
 */
function readAutosave(saved: string): { ok: true; scene: Scene; settings: RunSettings } | { ok: false; problem: string } {
  let obj: unknown;
  try {
    obj = JSON.parse(saved);
  } catch (e) {
    return { ok: false, problem: `it is not valid JSON (${(e as Error).message.slice(0, 80)})` };
  }
  if (typeof obj !== 'object' || obj === null || !('scene' in obj)) return { ok: false, problem: 'it holds no scene' };
  const o = obj as { scene: unknown; settings?: Record<string, unknown> };
  const r = parseScene(o.scene, { clearance: false });
  if (!r.ok) return { ok: false, problem: r.errors.slice(0, 2).map(formatSceneError).join('; ') };
  return { ok: true, scene: r.scene, settings: readSettings(typeof o.settings === 'object' && o.settings !== null ? o.settings : undefined) };
}

/** The scene to open: a link in the address bar wins over the autosave, the autosave over the default preset. */
export function initialScene(hash: string, saved: string | null): InitialScene {
  let problem: string | undefined;
  const fromHash = decodeRun(hash);
  if (fromHash.ok === true) {
    const r = parseScene(fromHash.run.scene);
    if (r.ok) return { scene: r.scene, settings: readSettings(fromHash.run.settings) };
    problem = `The link's scene was not loaded: ${r.errors.map(formatSceneError).join('; ')}`;
  } else if (fromHash.ok === false) {
    problem = `The link was not loaded: ${fromHash.error}`;
  }
  const withProblem = (s: InitialScene): InitialScene => (problem === undefined ? s : { ...s, problem });
  let clearAutosave = false;
  if (saved) {
    const a = readAutosave(saved);
    if (a.ok) return withProblem({ scene: a.scene, settings: a.settings });
    clearAutosave = true;
    const msg = `The autosaved scene could not be opened and was cleared: ${a.problem}`;
    problem = problem === undefined ? msg : `${problem}. ${msg}`;
  }
  const fallback = withProblem({ scene: getPreset(DEFAULT_PRESET)!, settings: { ...DEFAULT_RUN_SETTINGS } });
  return clearAutosave ? { ...fallback, clearAutosave } : fallback;
}

/** What the autosave stores: the scene and the settings beside it. */
export function autosaveText(scene: Scene, settings: RunSettings): string {
  return JSON.stringify({ scene, settings });
}

export type SceneFileResult = { ok: true; scene: Scene; message: string } | { ok: false; message: string };

/** A scene file's text (import or drop) read and checked; `source` names it in the message. */
export function readSceneFile(text: string, source: string): SceneFileResult {
  const r = parseScene(text);
  if (!r.ok) {
    const first = r.errors.slice(0, LISTED_SCENE_ERRORS).map(formatSceneError).join('; ');
    const more = r.errors.length > LISTED_SCENE_ERRORS ? ` (and ${r.errors.length - LISTED_SCENE_ERRORS} more)` : '';
    return { ok: false, message: `${source} was not loaded: ${first}${more}` };
  }
  return { ok: true, scene: r.scene, message: `Loaded ${r.scene.name} (${r.scene.walls.length} walls) from ${source}` };
}

/** The preset picker's entries: id and the preset's own name. */
export function presetChoices(): { id: string; label: string }[] {
  return PRESET_NAMES.map((id) => ({ id, label: getPreset(id)?.name ?? id }));
}

export function presetScene(name: string): Scene | undefined {
  return getPreset(name);
}

/** A file for the scene: its name made safe for a file name, and the scene JSON. */
export function sceneFile(scene: Scene): { name: string; text: string } {
  const base = (scene.name || 'scene').toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-|-$/g, '') || 'scene';
  return { name: `${base}.json`, text: serializeScene(scene) };
}

/** The address-bar hash (without '#') that reloads this scene with its seed and settings. */
export function shareHash(scene: Scene, settings: RunSettings): string {
  return encodeRun({ scene: JSON.parse(serializeScene(scene)), settings: { ...settings } });
}

/**
 * The longest link hash the app makes [characters]. Chat and mail clients, and people, cut or
 * mangle longer links; the presets need under 1000, a hand-drawn floor of ~500 walls fits.
 * An imported map with thousands of walls does not: it travels as a scene file.
 */
export const MAX_SHARE_HASH_CHARS = 8000;

export type ShareLink = { ok: true; hash: string } | { ok: false; message: string };

/** The hash of `shareHash`, or — when it would be too long to share — why not, and what to do instead. */
export function shareLink(scene: Scene, settings: RunSettings): ShareLink {
  const hash = shareHash(scene, settings);
  if (hash.length <= MAX_SHARE_HASH_CHARS) return { ok: true, hash };
  const kb = (n: number): string => `${Math.ceil(n / 1000)} kB`;
  return {
    ok: false,
    message: `This scene (${scene.walls.length} walls) needs a ${kb(hash.length)} link, more than a link can safely carry (${kb(MAX_SHARE_HASH_CHARS)}): share it as a file with Export scene instead`,
  };
}

/** An empty world for log replay: the log's own frame is the map frame. */
export function replayScene(base: Scene): Scene {
  return { ...base, name: 'log', walls: [], start: { ...IDENTITY_POSE }, goal: { x: 0, y: 0 } };
}

export interface Box {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

/** The world box the view fits [m]: the scene's walls, start and goal, or a replayed log's whole map. */
export function fitBox(scene: Scene, logGrid: OccupancyGrid | null): Box {
  let minX = Math.min(scene.start.x, scene.goal.x);
  let maxX = Math.max(scene.start.x, scene.goal.x);
  let minY = Math.min(scene.start.y, scene.goal.y);
  let maxY = Math.max(scene.start.y, scene.goal.y);
  for (const w of scene.walls) {
    minX = Math.min(minX, w[0], w[2]);
    maxX = Math.max(maxX, w[0], w[2]);
    minY = Math.min(minY, w[1], w[3]);
    maxY = Math.max(maxY, w[1], w[3]);
  }
  if (logGrid) {
    minX = logGrid.originX;
    minY = logGrid.originY;
    maxX = logGrid.originX + logGrid.width * logGrid.resolution;
    maxY = logGrid.originY + logGrid.height * logGrid.resolution;
  }
  if (maxX - minX < FIT_PAD_M) {
    minX -= FIT_PAD_M;
    maxX += FIT_PAD_M;
  }
  if (maxY - minY < FIT_PAD_M) {
    minY -= FIT_PAD_M;
    maxY += FIT_PAD_M;
  }
  return { minX, minY, maxX, maxY };
}
