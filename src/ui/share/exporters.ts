import type { Pose2 } from '../../core/pose.js';
import type { OccupancyGrid } from '../../core/types.js';
import type { McapExport } from '../run/protocol.js';
import type { RunState } from '../run/run-state.js';
import { mapPng, mapYamlPgm, trajectoryTsv, trajectoryTum } from './exports.js';

/** A file to save: its name, its bytes or text, its MIME type. */
export interface ExportFile {
  name: string;
  data: BlobPart;
  type: string;
}

/**
 * What an export gives: the files to save; or a sentence saying why there is nothing to save
 * yet; or files and a note for the user (what the file holds, what was left out).
 */
export type ExportResult = ExportFile[] | string | { files: ExportFile[]; note: string; level: 'info' | 'warn' };

/** One entry of the Export menu. A new export format is one more entry in `exporters()`. */
export interface Exporter {
  /** Id of its menu button (stable: tests and the docs name it). */
  id: string;
  label: string;
  files(): ExportResult | Promise<ExportResult>;
}

/**
 * What the exports read: the run the page holds, the map frame's pose in the world (the
 * scene's start; the identity for a log), the 2D canvas as a PNG, and the worker's MCAP of
 * the run.
 */
export interface ExportSources {
  run: RunState;
  mapToWorld(): Pose2;
  viewPng(): Promise<Blob | null>;
  mcap(): Promise<McapExport>;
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
    {
      id: 'export-tum',
      label: 'Export trajectory (TUM, for evo)',
      files: () => {
        if (src.run.times.length === 0) return NO_TRAJECTORY;
        const t = trajectoryTum(src.run, src.mapToWorld());
        const files: ExportFile[] = [{ name: 'trajectory.tum', data: t.estimate, type: 'text/plain' }];
        if (t.truth !== null) files.push({ name: 'groundtruth.tum', data: t.truth, type: 'text/plain' });
        return files;
      },
    },
    {
      id: 'export-mcap',
      label: 'Export session (MCAP, for Foxglove)',
      files: async () => {
        const r = await src.mcap();
        if (!r.ok) return r.message;
        return { files: [{ name: r.name, data: r.data, type: 'application/octet-stream' }], note: mcapNote(r), level: r.capped ? 'warn' : 'info' };
      },
    },
  ];
}

/** What the saved MCAP holds, and when the recording cap cut it short, that it did. */
export function mcapNote(r: Extract<McapExport, { ok: true }>): string {
  const what = `${r.name}: ${r.scans} scans over ${r.seconds.toFixed(1)} s, ${r.maps} map${r.maps === 1 ? '' : 's'}, ${(r.data.byteLength / 1e6).toFixed(1)} MB`;
  if (!r.capped) return `Saved ${what}`;
  return `Saved ${what}. The recording reached its ${(r.capBytes / 1e6).toFixed(0)} MB cap: the file holds the run up to there, not what came after`;
}
