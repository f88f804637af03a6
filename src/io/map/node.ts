/** Node file adapter for ROS map_server maps: `out.yaml` plus `out.pgm` beside it. */
import { readFileSync, statSync, writeFileSync } from 'node:fs';
import { basename, dirname, isAbsolute, join } from 'node:path';
import type { OccupancyGrid } from '../../core/types.js';
import { sceneFromMap, type MapScene, type MapSceneOptions } from './scene-from-map.js';
import { MapFormatError, mapServerToGrid, mapYaml, MAX_MAP_YAML_BYTES, MAX_PGM_BYTES, occupancyToPgm, parseMapYaml, parsePgm, type MapServerMeta, type Pgm } from './map-server.js';

/** Writes `yamlPath` and the PGM next to it (same name, .pgm); returns the PGM path. */
export function writeMapServerFiles(yamlPath: string, grid: OccupancyGrid): string {
  const pgmName = basename(yamlPath).replace(/\.ya?ml$/i, '') + '.pgm';
  const pgmPath = join(dirname(yamlPath), pgmName);
  writeFileSync(pgmPath, occupancyToPgm(grid));
  writeFileSync(yamlPath, mapYaml(grid, pgmName));
  return pgmPath;
}


function readBounded(path: string, max: number, what: string): Buffer {
  let size: number;
  try {
    size = statSync(path).size;
  } catch (e) {
    const code = (e as NodeJS.ErrnoException).code;
    throw new MapFormatError(`${path}: ${code === 'ENOENT' ? 'no such file' : (e as Error).message}`);
  }
  if (size > max) throw new MapFormatError(`${path}: ${size} bytes is too large for a ${what} (at most ${max})`);
  return readFileSync(path);
}

/** Reads the YAML and its image; errors are MapFormatError `file: line N: …`. */
export function readMapServer(yamlPath: string): { meta: MapServerMeta; pgm: Pgm; imagePath: string } {
  const text = readBounded(yamlPath, MAX_MAP_YAML_BYTES, 'map YAML').toString('utf8');
  let meta: MapServerMeta;
  try {
    meta = parseMapYaml(text);
  } catch (e) {
    throw new MapFormatError(`${yamlPath}: ${(e as Error).message}`);
  }
  const imagePath = isAbsolute(meta.image) ? meta.image : join(dirname(yamlPath), meta.image);
  if (!/\.pgm$/i.test(imagePath)) throw new MapFormatError(`${yamlPath}: image: '${meta.image}' is not a PGM (rumbo reads .pgm map images)`);
  let pgm: Pgm;
  try {
    pgm = parsePgm(new Uint8Array(readBounded(imagePath, MAX_PGM_BYTES, 'PGM map image')));
  } catch (e) {
    if (e instanceof MapFormatError && e.message.startsWith(imagePath)) throw e;
    throw new MapFormatError(`${imagePath}: ${(e as Error).message}`);
  }
  return { meta, pgm, imagePath };
}

export function readMapServerFiles(yamlPath: string): OccupancyGrid {
  const { meta, pgm } = readMapServer(yamlPath);
  return mapServerToGrid(meta, pgm);
}

/** A map_server map file as a scene (see scene-from-map.ts); errors name the file. */
export function loadMapScene(yamlPath: string, o: Omit<MapSceneOptions, 'yaw' | 'meta'> = {}): MapScene & { meta: MapServerMeta } {
  const { meta, pgm } = readMapServer(yamlPath);
  const grid = mapServerToGrid(meta, pgm);
  const name = o.name ?? basename(yamlPath).replace(/\.ya?ml$/i, '');
  return { ...sceneFromMap(grid, { ...o, name, yaw: meta.origin[2], meta }, yamlPath), meta };
}
