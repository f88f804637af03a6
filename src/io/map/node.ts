/** Node file adapter for ROS map_server maps: `out.yaml` plus `out.pgm` beside it. */
import { writeFileSync } from 'node:fs';
import { basename, dirname, isAbsolute, join } from 'node:path';
import type { OccupancyGrid } from '../../core/types.js';
import { AtomicFile, FileReadError, readBoundedFile, type OutputBatch } from '../files/node.js';
import { sceneFromMap, type MapScene, type MapSceneOptions } from './scene-from-map.js';
import { MapFormatError, mapServerToGrid, mapYaml, MAX_MAP_YAML_BYTES, MAX_PGM_BYTES, occupancyToPgm, parseMapYaml, parsePgm, type MapServerMeta, type Pgm } from './map-server.js';

/** The PGM written beside `yamlPath`: same name, .pgm. */
export function mapImagePath(yamlPath: string): string {
  return join(dirname(yamlPath), basename(yamlPath).replace(/\.ya?ml$/i, '') + '.pgm');
}

/**
 * Writes `yamlPath` and the PGM next to it (same name, .pgm); returns the PGM path. Both go
 * to temporary files first, so a failure leaves neither half written; given a batch, its
 * commit puts them in place.
 */
export function writeMapServerFiles(yamlPath: string, grid: OccupancyGrid, batch?: OutputBatch): string {
  const pgmPath = mapImagePath(yamlPath);
  const pgm = batch ? batch.add(pgmPath) : new AtomicFile(pgmPath);
  const yaml = batch ? batch.add(yamlPath) : new AtomicFile(yamlPath);
  try {
    writeFileSync(pgm.tmpPath, occupancyToPgm(grid));
    writeFileSync(yaml.tmpPath, mapYaml(grid, basename(pgmPath)));
    if (batch) return pgmPath;
    pgm.commit();
    yaml.commit();
  } catch (e) {
    pgm.abort();
    yaml.abort();
    throw e;
  }
  return pgmPath;
}


function readBounded(path: string, max: number, what: string): Buffer {
  try {
    return readBoundedFile(path, max, `a ${what}`);
  } catch (e) {
    if (e instanceof FileReadError) throw new MapFormatError(e.message);
    throw e;
  }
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
