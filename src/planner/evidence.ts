/**
 * The latest scans as planning evidence, on top of the SLAM map (a costmap's obstacle layer
 * with ray clearing, Marder-Eppstein et al. 2010): the cells a recent beam crossed are free,
 * whatever the map says, and every return is an obstacle at the exact point it was measured
 * (PlanningGrid.points), not somewhere in a cell.
 *
 * Why: a SLAM map draws walls where many noisy beams from many poses touched, so a wall's end
 * grows into a doorway by a few centimetres (GridSlam's log-odds smear, SeedSlam's line
 * endpoints overshooting), and a 0.5 m gap can look 0.4 m wide. The scans the robot took in the
 * last second see the gap from where the robot is now, in the same frame as its pose estimate:
 * near the robot they are the better map.
 */
import type { Pose2 } from '../core/pose.js';
import type { Scan } from '../core/types.js';
import { addObstaclePoint, FREE, OCCUPIED, type PlanningGrid } from './planning-grid.js';

export interface EvidenceOptions {
  /** How many of the latest scans count (at 5 Hz, 5 scans = the last second). */
  scans: number;
  /** Beams clear the cells they crossed up to this range [m]. */
  clearRange: number;
  /** Returns up to this range are obstacle points [m]. */
  markRange: number;
}

export const DEFAULT_EVIDENCE: Readonly<EvidenceOptions> = Object.freeze({
  // One second: enough beams to fill a doorway's edges, little enough motion that the poses agree to millimetres.
  scans: 5,
  // The LDS's whole range: a beam that went through a doorway 5 m away proves it open, whatever
  // a line map drew across it. Only cells a beam passed near the centre of are cleared, and never
  // the cell of its return, so a far wall keeps its cells between two beams.
  clearRange: 6,
  // The whole range too: a wall the robot sees now is a wall, whether or not the map has it yet
  // (a line map may miss a wall seen only at a grazing angle; a plan through it would stand
  // until the robot came within a shorter range of it). At 6 m the 1° beams are 10 cm apart,
  // still too close together for the robot to be planned between them.
  markRange: 6,
});

/** A cell is cleared only when a beam passes this close to its centre [cells]: grazing beams leave wall cells alone. */
const CLEAR_NEAR_CENTRE = 0.35;
/** Beams clear up to this much short of their return [cells]: the return's own cell stays the return's. */
const CLEAR_SHORT_OF_HIT = 0.5;

export interface PlacedScan {
  /** The robot's estimated pose (map frame) when the scan was taken. */
  pose: Pose2;
  scan: Scan;
}

/** The last few scans with the poses they were taken at. */
export class RecentScans {
  private list: PlacedScan[] = [];

  constructor(private readonly keep: number) {}

  push(pose: Pose2, scan: Scan): void {
    this.list.push({ pose: { ...pose }, scan });
    if (this.list.length > this.keep) this.list.shift();
  }

  clear(): void {
    this.list = [];
  }

  get scans(): readonly PlacedScan[] {
    return this.list;
  }
}

/**
 * Clears the cells of `g` that the beam from (x, y) along the unit vector (dx, dy) crossed within
 * `length` [m], where it passed within CLEAR_NEAR_CENTRE of the cell's centre. Visits the cells
 * the beam crosses in order (Amanatides & Woo 1987).
 */
function clearBeam(g: PlanningGrid, x: number, y: number, dx: number, dy: number, length: number): void {
  const res = g.resolution;
  const lim = CLEAR_NEAR_CENTRE * res;
  const { width: W, height: H, state, points } = g;
  const fx = (x - g.originX) / res;
  const fy = (y - g.originY) / res;
  let cx = Math.floor(fx);
  let cy = Math.floor(fy);
  const sx = dx > 0 ? 1 : -1;
  const sy = dy > 0 ? 1 : -1;
  // Beam length [cells] to the next vertical / horizontal cell boundary, and between two of them.
  const ddx = dx !== 0 ? Math.abs(1 / dx) : Infinity;
  const ddy = dy !== 0 ? Math.abs(1 / dy) : Infinity;
  let tx = dx !== 0 ? (sx > 0 ? cx + 1 - fx : fx - cx) * ddx : Infinity;
  let ty = dy !== 0 ? (sy > 0 ? cy + 1 - fy : fy - cy) * ddy : Infinity;
  const L = length / res;
  for (let t = 0; t <= L; ) {
    if (cx < 0 || cy < 0 || cx >= W || cy >= H) return;
    // Perpendicular distance of the cell centre to the beam, and how far along the beam it lies [cells].
    const ox = cx + 0.5 - fx;
    const oy = cy + 0.5 - fy;
    if (Math.abs(ox * dy - oy * dx) * res <= lim && ox * dx + oy * dy <= L) {
      const i = cy * W + cx;
      if (state[i] === OCCUPIED) points.delete(i);
      state[i] = FREE;
    }
    if (tx < ty) {
      t = tx;
      tx += ddx;
      cx += sx;
    } else {
      t = ty;
      ty += ddy;
      cy += sy;
    }
  }
}

/**
 * Applies the scans to the planning grid: cells their beams crossed become FREE, then every
 * return within markRange becomes an obstacle point (returns win: a beam that grazed a wall
 * never erases the wall another beam hit).
 */
export function applyEvidence(g: PlanningGrid, scans: readonly PlacedScan[], o: EvidenceOptions = DEFAULT_EVIDENCE): void {
  const short = CLEAR_SHORT_OF_HIT * g.resolution;
  for (const { pose, scan } of scans) {
    for (let k = 0; k < scan.ranges.length; k++) {
      const r = scan.ranges[k]!;
      if (!Number.isFinite(r)) continue;
      const a = pose.theta + scan.angleMin + k * scan.angleIncrement;
      clearBeam(g, pose.x, pose.y, Math.cos(a), Math.sin(a), Math.min(r - short, o.clearRange));
    }
  }
  for (const { pose, scan } of scans) {
    const c = Math.cos(pose.theta);
    const s = Math.sin(pose.theta);
    for (let k = 0; k < scan.ranges.length; k++) {
      const r = scan.ranges[k]!;
      if (!Number.isFinite(r) || r > o.markRange) continue;
      const a = scan.angleMin + k * scan.angleIncrement;
      const lx = r * Math.cos(a);
      const ly = r * Math.sin(a);
      addObstaclePoint(g, pose.x + c * lx - s * ly, pose.y + s * lx + c * ly);
    }
  }
}
