/** Test helper: how well two worlds' ray casts agree from the same poses. */
import type { Pose2 } from '../../../src/core/pose.js';
import type { LidarParams } from '../../../src/core/params.js';
import { World } from '../../../src/sim/world.js';

export interface Agreement {
  beams: number;
  /** Beams that hit in exactly one of the worlds. */
  oneHit: number;
  /**
   * Per beam that hits in both: how far the second world's hit lies from the first's wall,
   * across that wall (|Δrange|·sin incidence) [m], sorted. A wall rasterised into cells
   * comes back as the outline of its cells, up to one cell in front of the line; along a
   * grazing ray that is many cells of range, across the wall it stays within a cell.
   */
  across: number[];
  /** Fraction of all beams that both miss, or both hit within `tol` across the wall. */
  agree(tol: number): number;
  quantile(q: number): number;
}

export function rayAgreement(a: World, b: World, poses: readonly Pose2[], lidar: LidarParams): Agreement {
  const ra = new Float32Array(lidar.beams);
  const rb = new Float32Array(lidar.beams);
  const across: number[] = [];
  let oneHit = 0;
  let bothMiss = 0;
  for (const p of poses) {
    a.castScan(p, lidar, ra);
    b.castScan(p, lidar, rb);
    for (let i = 0; i < lidar.beams; i++) {
      const ha = Number.isFinite(ra[i]!);
      const hb = Number.isFinite(rb[i]!);
      if (ha && hb) {
        const ang = p.theta + lidar.mountYaw + (i * 2 * Math.PI) / lidar.beams;
        const dx = Math.cos(ang);
        const dy = Math.sin(ang);
        const w = a.wall(a.nearestWall(p.x + ra[i]! * dx, p.y + ra[i]! * dy).index);
        const len = Math.hypot(w.x2 - w.x1, w.y2 - w.y1);
        const sin = len > 0 ? Math.abs(dx * (w.y2 - w.y1) - dy * (w.x2 - w.x1)) / len : 1;
        across.push(Math.abs(ra[i]! - rb[i]!) * sin);
      } else if (ha !== hb) oneHit++;
      else bothMiss++;
    }
  }
  across.sort((x, y) => x - y);
  const beams = poses.length * lidar.beams;
  return {
    beams,
    oneHit,
    across,
    agree: (tol) => (bothMiss + across.filter((d) => d <= tol).length) / beams,
    quantile: (q) => across[Math.min(across.length - 1, Math.floor(q * across.length))] ?? NaN,
  };
}
