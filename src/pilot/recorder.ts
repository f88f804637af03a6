/**
 * The run as a CARMEN log, one ODOM, ROBOTLASER1 and TRUEPOS (when there is truth) per
 * scan, in the same shape as `rumbo sim --commands --log` writes (src/cli/sim-open.ts), so
 * every closed-loop run is also a dataset `rumbo slam` and `rumbo eval` read. Pure: the
 * records go to a sink you pass (a file writer in Node, an array in a Worker).
 */
import type { RobotParams } from '../core/params.js';
import type { Pose2 } from '../core/pose.js';
import type { CarmenRecord } from '../io/carmen/types.js';
import type { PilotFrame } from './frame.js';

export class CarmenRecorder {
  records = 0;
  constructor(
    private readonly sink: (rec: CarmenRecord) => void,
    private readonly robot: RobotParams,
    private readonly host = 'rumbo-pilot',
  ) {}

  /** PARAM lines describing the robot, once at the start. */
  header(params: Record<string, string | number> = {}): void {
    const all: Record<string, string | number> = {
      robot_wheel_base: this.robot.wheelBase,
      robot_body_radius: this.robot.bodyRadius,
      ...params,
    };
    for (const [name, value] of Object.entries(all)) // CARMEN fields are space-separated: no spaces inside a value.
      this.emit({ type: 'PARAM', name, value: String(value).replace(/\s+/g, '_') });
  }

  /** Records one Pilot step; pass it as the Pilot's onFrame. */
  frame(f: PilotFrame, raw: { odometryRaw: Pose2; truthWorld?: Pose2 }): void {
    const st = { stamp: f.scan.stamp, host: this.host, loggerStamp: f.scan.stamp };
    const odom = raw.odometryRaw;
    const tv = (f.command.left + f.command.right) / 2;
    const rv = (f.command.right - f.command.left) / this.robot.wheelBase;
    // CARMEN has no NaN: a missing return is written as the maximum range (as sim-open does).
    const ranges = new Float32Array(f.scan.ranges.length);
    for (let i = 0; i < ranges.length; i++) {
      const r = f.scan.ranges[i]!;
      ranges[i] = Number.isFinite(r) ? r : f.scan.rangeMax;
    }
    this.emit({ type: 'ODOM', pose: odom, tv, rv, accel: 0, ...st });
    this.emit({
      type: 'ROBOTLASER1',
      laserType: 0,
      startAngle: f.scan.angleMin,
      fov: f.scan.angleIncrement * f.scan.ranges.length,
      angularResolution: f.scan.angleIncrement,
      maxRange: f.scan.rangeMax,
      accuracy: 0.01,
      remissionMode: 0,
      ranges,
      remissions: new Float32Array(0),
      laserPose: odom,
      robotPose: odom,
      tv,
      rv,
      forwardSafetyDist: 0,
      sideSafetyDist: 0,
      turnAxis: 0,
      ...st,
    });
    if (raw.truthWorld) this.emit({ type: 'TRUEPOS', truePose: raw.truthWorld, odomPose: odom, ...st });
    if (f.outcome && !this.ended) {
      this.ended = true;
      this.emit({ type: 'COMMENT', text: `outcome ${f.outcome.kind}: ${f.outcome.reason}` });
    }
  }

  private ended = false;

  private emit(rec: CarmenRecord): void {
    this.records++;
    this.sink(rec);
  }
}
