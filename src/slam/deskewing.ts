/**
 * A SLAM engine fed swept scans deskewed before it sees them, for an engine that does not
 * deskew them itself (GridSlam today; SeedSlam does its own, with a second pass on the
 * matched motion). Each swept scan (`timeIncrement ≠ 0`, the real LDS, the simulator with
 * motion distortion) becomes the instantaneous scan at its stamp (`deskewScan`,
 * src/core/deskew.ts: exact on walls) with the motion over its revolution from a
 * `ScanMotionTracker` (src/core/scan-motion.ts): the odometry's when the robot could have
 * made it, else the last trusted motion braked at full deceleration; the engine's own motion
 * between its last two poses becomes the trusted one whenever it corrected the pose. The
 * scan is inserted as deskewed, so there is no second pass here: an engine that wants one
 * deskews inside, between its match and its map update.
 */
import type { SlamEngine, SlamMap, SlamUpdate } from '../core/contracts.js';
import { deskewScan } from '../core/deskew.js';
import { between, type Pose2 } from '../core/pose.js';
import { ScanMotionTracker, type MotionLimits } from '../core/scan-motion.js';
import { isSwept, type Odometry, type Scan } from '../core/types.js';

export class DeskewingSlam implements SlamEngine {
  readonly name: string;
  readonly map: SlamMap;
  private readonly motion: ScanMotionTracker;
  private last: Pose2 | null = null;

  constructor(
    readonly inner: SlamEngine,
    limits: Partial<MotionLimits> = {},
  ) {
    this.name = inner.name;
    this.map = inner.map;
    this.motion = new ScanMotionTracker(limits);
  }

  update(scan: Scan, odometry: Odometry): SlamUpdate {
    const m = isSwept(scan) ? this.motion.predict(scan.stamp, odometry?.pose) : null;
    const u = this.inner.update(m ? deskewScan(scan, m.twist, m.accel) : scan, odometry);
    if (m && u.info.corrected && this.last) this.motion.correct(between(this.last, u.pose));
    this.last = { ...u.pose };
    if (m) u.info.deskew = { source: m.source, twist: m.twist, accel: m.accel, iterated: false, ...(m.note !== undefined ? { note: m.note } : {}) };
    return u;
  }

  pose(): Pose2 {
    return this.inner.pose();
  }

  trajectory(): Pose2[] {
    return this.inner.trajectory();
  }
}
