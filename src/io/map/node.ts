/** Node file adapter for ROS map_server maps: `out.yaml` plus `out.pgm` beside it. */
import { readFileSync, writeFileSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';
import type { OccupancyGrid } from '../../core/types.js';
import { mapServerToGrid, mapYaml, occupancyToPgm, parseMapYaml, parsePgm } from './map-server.js';

/** Writes `yamlPath` and the PGM next to it (same name, .pgm); returns the PGM path. */
export function writeMapServerFiles(yamlPath: string, grid: OccupancyGrid): string {
  const pgmName = basename(yamlPath).replace(/\.ya?ml$/i, '') + '.pgm';
  const pgmPath = join(dirname(yamlPath), pgmName);
  writeFileSync(pgmPath, occupancyToPgm(grid));
  writeFileSync(yamlPath, mapYaml(grid, pgmName));
  return pgmPath;
}

export function readMapServerFiles(yamlPath: string): OccupancyGrid {
  const meta = parseMapYaml(readFileSync(yamlPath, 'utf8'));
  const img = meta.image.startsWith('/') ? meta.image : join(dirname(yamlPath), meta.image);
  return mapServerToGrid(meta, parsePgm(new Uint8Array(readFileSync(img))));
}
