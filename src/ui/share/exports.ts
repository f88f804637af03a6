import type { OccupancyGrid } from '../../core/types.js';
import { mapYaml, occupancyToPgm } from '../../io/map/map-server.js';
import { gridToRgba } from '../layers/occupancy-grid.js';
import type { RunState } from '../run/run-state.js';

/** A ROS map_server map (YAML naming `<base>.pgm`, trinary PGM), in the SLAM map frame. */
export function mapYamlPgm(grid: OccupancyGrid, base: string): { yaml: string; pgm: Uint8Array } {
  return { yaml: mapYaml(grid, `${base}.pgm`), pgm: occupancyToPgm(grid) };
}

/** The grid as a PNG in the ROS map palette (one pixel per cell, north up). */
export async function mapPng(grid: OccupancyGrid): Promise<Blob> {
  const c = document.createElement('canvas');
  c.width = grid.width;
  c.height = grid.height;
  const ctx = c.getContext('2d')!;
  const img = ctx.createImageData(grid.width, grid.height);
  gridToRgba(grid, img.data);
  // Opaque PNG: unknown cells keep their grey instead of the view's transparency.
  for (let i = 3; i < img.data.length; i += 4) img.data[i] = 255;
  ctx.putImageData(img, 0, 0);
  return new Promise((resolve, reject) => c.toBlob((b) => (b ? resolve(b) : reject(new Error('PNG encoding failed'))), 'image/png'));
}

/**
 * The run's trajectories as TSV, one line per scan: time [s], the estimate (map frame), the
 * odometry (odom frame) and the truth (world frame) when it exists, as x [m], y [m], theta [rad].
 * The first five columns are `index stamp x y theta`, like `rumbo slam --out`.
 */
export function trajectoryTsv(run: RunState): string {
  const n = run.times.length;
  const hasTruth = run.truth.length >= 3 * n && n > 0;
  const lines = [`# index\tstamp\tx\ty\ttheta\todom_x\todom_y\todom_theta${hasTruth ? '\ttrue_x\ttrue_y\ttrue_theta' : ''}`];
  const f = (v: number | undefined): string => (v === undefined || !Number.isFinite(v) ? 'nan' : v.toFixed(4));
  for (let i = 0; i < n; i++) {
    const row = (t: typeof run.est): string[] => [f(t.data[3 * i]), f(t.data[3 * i + 1]), f(t.data[3 * i + 2])];
    const cols = [String(i), f(run.times.data[i]), ...row(run.est), ...row(run.odom)];
    if (hasTruth) cols.push(...row(run.truth));
    lines.push(cols.join('\t'));
  }
  return lines.join('\n') + '\n';
}
