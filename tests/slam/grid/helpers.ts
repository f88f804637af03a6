/** Building grids and match fields for GridSlam unit tests. */
import type { Pose2 } from '../../../src/core/pose.js';
import type { Scan } from '../../../src/core/types.js';
import { insertScan } from '../../../src/slam/grid/insert-scan.js';
import type { MatchGrid } from '../../../src/slam/grid/match-grid.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { COARSE, ProbabilityGrid, UNKNOWN_MATCH_PROB } from '../../../src/slam/grid/probability-grid.js';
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
  return { resolution: g.resolution, originX: g.originX, originY: g.originY, width: g.width, height: g.height, values: g.prob, outside: UNKNOWN_MATCH_PROB, seen: g.logOdds };
}

export function coarseField(g: ProbabilityGrid): MatchGrid {
  return {
    resolution: g.resolution * COARSE,
    originX: g.originX,
    originY: g.originY,
    width: g.coarseWidth,
    height: g.coarseHeight,
    values: g.coarse,
    outside: UNKNOWN_MATCH_PROB,
  };
}

export function angleErr(a: number, b: number): number {
  return Math.abs(Math.atan2(Math.sin(a - b), Math.cos(a - b)));
}
