/** Building grids and match fields for GridSlam unit tests. */
import type { Pose2 } from '../../../src/core/pose.js';
import type { Scan } from '../../../src/core/types.js';
import { insertScan } from '../../../src/slam/grid/insert-scan.js';
import type { MatchGrid } from '../../../src/slam/grid/match-grid.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { matchFields } from '../../../src/slam/grid/match.js';
import { ProbabilityGrid } from '../../../src/slam/grid/probability-grid.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';

export function gridFrom(scans: { scan: Scan; pose: Pose2 }[], resolution = P.resolution): ProbabilityGrid {
  const g = new ProbabilityGrid(resolution);
  let id = 0;
  for (const { scan, pose } of scans) {
    const prep = prepareScan(scan, P.maxRange, P.clearDistance, P.matchPoints);
    insertScan(g, pose, prep.hits, prep.clears, ++id, P);
  }
  return g;
}

export function fineField(g: ProbabilityGrid): MatchGrid {
  return matchFields(g).fine;
}

export function coarseField(g: ProbabilityGrid): MatchGrid {
  return matchFields(g).coarse;
}

export function angleErr(a: number, b: number): number {
  return Math.abs(Math.atan2(Math.sin(a - b), Math.cos(a - b)));
}
