/**
 * A ROS map_server map (its YAML and its PGM, given together) as the scene to edit and
 * simulate in, without the DOM: the same reading and the same scene as `rumbo sim --scene
 * map.yaml` (src/io/map): occupied cells traced into walls, start and goal picked in free
 * space. Sizes are checked before reading; any problem is one sentence naming the file.
 */
import { MapFormatError, mapServerToGrid, MAX_MAP_YAML_BYTES, MAX_PGM_BYTES, parseMapYaml, parsePgm, type MapServerMeta, type Pgm } from '../../io/map/map-server.js';
import { sceneFromMap } from '../../io/map/scene-from-map.js';
import type { Scene } from '../../scene/types.js';
import { readBytesFile, readTextFile, type GivenFile } from './file-read.js';
import { MAP_IMAGE_NAME, MAP_YAML_NAME } from './map-files.js';


export type MapImport = { ok: true; scene: Scene; message: string } | { ok: false; message: string };

/** The last part of a path as map_server writes it (either slash). */
function baseName(path: string): string {
  return path.split(/[\\/]/).pop() ?? path;
}

/** The image the YAML names among the given PGMs: by name, else the only one (a browser may have renamed it "map (1).pgm"). */
function pickImage(yamlName: string, image: string, pgms: readonly GivenFile[]): { file: GivenFile } | { message: string } {
  const want = baseName(image);
  const exact = pgms.find((f) => f.name === want) ?? pgms.find((f) => f.name.toLowerCase() === want.toLowerCase());
  if (exact) return { file: exact };
  if (pgms.length === 1) return { file: pgms[0]! };
  if (pgms.length === 0) return { message: `${yamlName} needs its image ${want}: pick or drop both files together` };
  return { message: `${yamlName} names ${want}, which is not among ${pgms.map((f) => f.name).join(', ')}` };
}

/** Reads the map from `files` (the YAML and its PGM, in any order) and builds its scene. */
export async function importMapFiles(files: readonly GivenFile[]): Promise<MapImport> {
  const yamls = files.filter((f) => MAP_YAML_NAME.test(f.name));
  const pgms = files.filter((f) => MAP_IMAGE_NAME.test(f.name));
  if (yamls.length === 0) {
    return { ok: false, message: `A ROS map is a .yaml and its .pgm: give both together${pgms.length ? ` (got only ${pgms.map((f) => f.name).join(', ')})` : ''}` };
  }
  if (yamls.length > 1) return { ok: false, message: `One map at a time: got ${yamls.map((f) => f.name).join(', ')}` };
  const yamlFile = yamls[0]!;
  const text = await readTextFile(yamlFile, MAX_MAP_YAML_BYTES, 'a map YAML');
  if (!text.ok) return text;
  let meta: MapServerMeta;
  try {
    meta = parseMapYaml(text.value);
  } catch (e) {
    return { ok: false, message: `${yamlFile.name} was not loaded: ${(e as Error).message}` };
  }
  if (!MAP_IMAGE_NAME.test(meta.image)) return { ok: false, message: `${yamlFile.name} was not loaded: image: '${meta.image}' is not a PGM (rumbo reads .pgm map images)` };
  const picked = pickImage(yamlFile.name, meta.image, pgms);
  if ('message' in picked) return { ok: false, message: picked.message };
  const imageFile = picked.file;
  const bytes = await readBytesFile(imageFile, MAX_PGM_BYTES, 'a PGM map image');
  if (!bytes.ok) return bytes;
  let pgm: Pgm;
  try {
    pgm = parsePgm(bytes.value);
  } catch (e) {
    return { ok: false, message: `${imageFile.name} was not loaded: ${(e as Error).message}` };
  }
  const name = yamlFile.name.replace(MAP_YAML_NAME, '');
  try {
    const grid = mapServerToGrid(meta, pgm);
    const m = sceneFromMap(grid, { name, yaw: meta.origin[2], meta }, yamlFile.name);
    const renamed = imageFile.name === baseName(meta.image) ? '' : ` (as its image ${baseName(meta.image)})`;
    const message =
      `Loaded ${yamlFile.name} + ${imageFile.name}${renamed}: ${pgm.width}×${pgm.height} cells → ${m.scene.walls.length} walls; ` +
      `start and goal picked in free space (move them with the Start pose and Goal tools)`;
    return { ok: true, scene: m.scene, message };
  } catch (e) {
    if (e instanceof MapFormatError) {
      // The CLI's way out (--start/--goal) is not the app's: here the scene is not made at all.
      const why = e.message.replace(new RegExp(`^${escapeRegExp(yamlFile.name)}: `), '').replace(/; give --(start and --goal|goal)$/, '');
      return { ok: false, message: `${yamlFile.name} was not loaded: ${why}` };
    }
    throw e;
  }
}

function escapeRegExp(s: string): string {
  return s.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');
}
