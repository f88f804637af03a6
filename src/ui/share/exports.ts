import { compose, inverse, type Pose2 } from '../../core/pose.js';
import type { OccupancyGrid } from '../../core/types.js';
import { mapYaml, occupancyToPgm } from '../../io/map/map-server.js';
import { formatTum, type TumPose } from '../../io/tum/index.js';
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
 * The run's trajectories as TSV, one line per scan: the scan's stamp [s], the estimate (map
 * frame), the odometry (odom frame) and the truth (world frame) when it exists, as x [m],
 * y [m], theta [rad]. The first five columns are `index stamp x y theta`, like `rumbo slam --out`.
 */
export function trajectoryTsv(run: RunState): string {
  const n = run.times.length;
  const truth = hasTruth(run);
  const lines = [`# index\tstamp\tx\ty\ttheta\todom_x\todom_y\todom_theta${truth ? '\ttrue_x\ttrue_y\ttrue_theta' : ''}`];
  const f = (v: number | undefined): string => (v === undefined || !Number.isFinite(v) ? 'nan' : v.toFixed(4));
  for (let i = 0; i < n; i++) {
    const row = (t: typeof run.est): string[] => [f(t.data[3 * i]), f(t.data[3 * i + 1]), f(t.data[3 * i + 2])];
    const cols = [String(i), f(run.stamps.data[i]), ...row(run.est), ...row(run.odom)];
    if (truth) cols.push(...row(run.truth));
    lines.push(cols.join('\t'));
  }
  return lines.join('\n') + '\n';
}

/** The run's truth is recorded when there is one pose per scan (a simulation; a log has none). */
export function hasTruth(run: RunState): boolean {
  return run.times.length > 0 && run.truth.length >= 3 * run.times.length;
}

/**
 * The run's trajectories as TUM files for evo (`stamp x y z qx qy qz qw`, the scans' own
 * stamps): the SLAM estimate and, in simulation, the true pose, both in the map frame (the
 * start pose is its origin), so `evo_ape tum groundtruth.tum trajectory.tum` compares them
 * with no alignment. `mapToWorld` is the map frame's pose in the world (the scene's start).
 */
export function trajectoryTum(run: RunState, mapToWorld: Pose2): { estimate: string; truth: string | null } {
  const n = run.times.length;
  const poses = (pick: (i: number) => Pose2): TumPose[] => Array.from({ length: n }, (_, i) => ({ stamp: run.stamps.data[i]!, pose: pick(i) }));
  const at = (t: typeof run.est, i: number): Pose2 => ({ x: t.data[3 * i]!, y: t.data[3 * i + 1]!, theta: t.data[3 * i + 2]! });
  const estimate = formatTum(
    poses((i) => at(run.est, i)),
    ['rumbo: SLAM estimate, map frame (origin = start pose)'],
  );
  if (!hasTruth(run)) return { estimate, truth: null };
  const mapFromWorld = inverse(mapToWorld);
  const truth = formatTum(
    poses((i) => compose(mapFromWorld, at(run.truth, i))),
    ['rumbo: true pose (simulator), map frame (origin = start pose)'],
  );
  return { estimate, truth };
}
