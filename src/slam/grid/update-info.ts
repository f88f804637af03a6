/**
 * What one GridSlam update reports (GridSlamInfo), and the record an update fills in as it
 * goes through the stages; GridSlam.finishUpdate closes it.
 */
import type { SlamInfo } from '../../core/contracts.js';
import type { Pose2 } from '../../core/pose.js';
import type { PreparedScan } from './scan-points.js';

export interface GridSlamInfo extends SlamInfo {
  score: number;
  /** Fraction of matched points that fell on observed cells. */
  overlap: number;
  mode: 'odometry' | 'scan-only';
  /** The match needed no correlative search (prediction was good). */
  quick: boolean;
  nodeAdded: boolean;
  nodes: number;
  submaps: number;
  loopClosures: number;
  rejectedClosures: number;
  segment: number;
  matchMs: number;
  insertMs: number;
  closureMs: number;
  optimizeMs: number;
  /** Online odometry calibration applied to this scan's prediction: distance and turn factors (1 = none yet). */
  odometryScale: number;
  odometryTurnScale: number;
  /** The hypothesis the accepted match started from ('none' without a match; see predict.ts). */
  hypothesis: string;
  /** Learnt odometry error per unit of motion (m + rad): translation [m], rotation [rad]. */
  odometryError: { translation: number; rotation: number };
}

/** One update in progress: the prepared scan, the info being filled in, and its notes and warnings. */
export interface UpdateRecord {
  readonly stamp: number;
  readonly scan: PreparedScan;
  /** performance.now() when the update started. */
  readonly t0: number;
  readonly info: GridSlamInfo;
  readonly notes: string[];
  readonly warnings: string[];
  /** The matcher was run on this scan (not a repeat, not too few returns, not a segment's first). */
  tried: boolean;
  /** Where a verified wide search placed this scan while it waits for the next to confirm (local frame). */
  found?: Pose2;
}

/** t0: performance.now() when the update started. */
export function startRecord(stamp: number, scan: PreparedScan, segment: number, t0: number): UpdateRecord {
  const info: GridSlamInfo = {
    corrected: false,
    elapsedMs: 0,
    score: 0,
    overlap: 0,
    mode: 'odometry',
    quick: false,
    nodeAdded: false,
    nodes: 0,
    submaps: 0,
    loopClosures: 0,
    rejectedClosures: 0,
    segment,
    matchMs: 0,
    insertMs: 0,
    closureMs: 0,
    optimizeMs: 0,
    odometryScale: 1,
    odometryTurnScale: 1,
    hypothesis: 'none',
    odometryError: { translation: 0, rotation: 0 },
  };
  return { stamp, scan, t0, info, notes: [], warnings: [], tried: false };
}
