import type { OccupancyGrid } from '../../core/types.js';
import type { RunState } from '../run/run-state.js';
import { mapPng, mapYamlPgm, trajectoryTsv } from './exports.js';

/** A file to save: its name, its bytes or text, its MIME type. */
export interface ExportFile {
  name: string;
  data: BlobPart;
  type: string;
}

/** One entry of the Export menu. A new export format is one more entry in `exporters()`. */
export interface Exporter {
  /** Id of its menu button (stable: tests and the docs name it). */
  id: string;
  label: string;
  /** The files to save, or a sentence saying why there is nothing to save yet. */
  files(): ExportFile[] | string | Promise<ExportFile[] | string>;
}

/** What the exports read: the run the page holds and, for the view, the 2D canvas as a PNG. */
export interface ExportSources {
  run: RunState;
  viewPng(): Promise<Blob | null>;
}

const NO_MAP = 'No map yet: run the robot or replay a log first';
const NO_TRAJECTORY = 'No trajectory yet: run the robot or replay a log first';

/** The Export menu, in menu order. */
export function exporters(src: ExportSources): Exporter[] {
  const withGrid = (make: (g: OccupancyGrid) => ExportFile[] | Promise<ExportFile[]>) => (): ExportFile[] | string | Promise<ExportFile[]> => {
    const g = src.run.grid;
    return g ? make(g) : NO_MAP;
  };
  return [
    {
      id: 'export-map',
      label: 'Export map (YAML + PGM)',
      files: withGrid((g) => {
        const { yaml, pgm } = mapYamlPgm(g, 'map');
        return [
          { name: 'map.yaml', data: yaml, type: 'text/yaml' },
          { name: 'map.pgm', data: pgm as BlobPart, type: 'image/x-portable-graymap' },
        ];
      }),
    },
    { id: 'export-png', label: 'Export map (PNG)', files: withGrid(async (g) => [{ name: 'map.png', data: await mapPng(g), type: 'image/png' }]) },
    {
      id: 'export-view',
      label: 'Export view (PNG)',
      files: async () => {
        const b = await src.viewPng();
        return b ? [{ name: 'view.png', data: b, type: 'image/png' }] : [];
      },
    },
    {
      id: 'export-traj',
      label: 'Export trajectory (TSV)',
      files: () => (src.run.times.length === 0 ? NO_TRAJECTORY : [{ name: 'trajectory.tsv', data: trajectoryTsv(src.run), type: 'text/tab-separated-values' }]),
    },
  ];
}
