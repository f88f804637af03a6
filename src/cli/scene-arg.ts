/**
 * `--scene` for `rumbo sim`: a preset, a generated scenario, a rumbo-scene JSON file, or a
 * ROS map_server map (`.yaml` + its PGM), with `--start`/`--goal` overriding the scene's.
 */
import type { Point2, Pose2 } from '../core/pose.js';
import { loadSceneArg, SceneLoadError } from '../io/scene/load-node.js';
import { parseScene } from '../io/scene/parse.js';
import { isPresetName } from '../scene/presets.js';
import { formatSceneError } from '../io/scene/errors.js';
import type { Scene } from '../scene/types.js';
import { loadMapScene } from '../io/map/node.js';
import { MapFormatError } from '../io/map/map-server.js';
import { getScenario, isScenarioName } from '../scene/scenarios.js';
import { CliError } from './errors.js';

export interface LoadedScene {
  scene: Scene;
  source: string;
  /** What the user should know about how the scene was made (picked start/goal, map size). */
  notes: string[];
}

const fmt = (x: number): string => x.toFixed(2);

export function loadSceneOption(arg: string, o: { start?: Pose2; goal?: Point2; scenarios?: boolean } = {}): LoadedScene {
  if (/\.ya?ml$/i.test(arg)) {
    try {
      const m = loadMapScene(arg, { ...(o.start ? { start: o.start } : {}), ...(o.goal ? { goal: o.goal } : {}) });
      const { start, goal } = m.scene;
      const notes = [
        `${arg}: ${m.counts.occupied} occupied, ${m.counts.free} free, ${m.counts.unknown} unknown cells → ${m.scene.walls.length} wall segments`,
      ];
      if (m.picked.start) notes.push(`start picked in free space: --start ${fmt(start.x)},${fmt(start.y)},${fmt(start.theta)}`);
      if (m.picked.goal) notes.push(`goal picked in free space: --goal ${fmt(goal.x)},${fmt(goal.y)}`);
      return { scene: m.scene, source: arg, notes };
    } catch (e) {
      if (e instanceof MapFormatError) throw new CliError(e.message);
      throw e;
    }
  }
  let loaded: { scene: Scene; source: string };
  if (o.scenarios && !isPresetName(arg) && isScenarioName(arg)) loaded = { scene: getScenario(arg).scene, source: arg };
  else {
    try {
      loaded = loadSceneArg(arg);
    } catch (e) {
      if (e instanceof SceneLoadError) throw new CliError(e.message);
      throw e;
    }
  }
  if (!o.start && !o.goal) return { ...loaded, notes: [] };
  const r = parseScene({ ...loaded.scene, ...(o.start ? { start: o.start } : {}), ...(o.goal ? { goal: o.goal } : {}) });
  if (!r.ok) throw new CliError(`${arg} with --start/--goal: ${r.errors.slice(0, 2).map(formatSceneError).join('; ')}`);
  return { scene: r.scene, source: loaded.source, notes: [] };
}

/** The scene file (and a map's image) as inputs no output may overwrite. */
export function sceneInputs(scene: string): { option: string; path: string }[] {
  const out = [{ option: '--scene', path: scene }];
  if (/\.ya?ml$/i.test(scene)) out.push({ option: '--scene (its image)', path: scene.replace(/\.ya?ml$/i, '.pgm') });
  return out;
}
