/**
 * The run as a CARMEN log, one ODOM, ROBOTLASER1 and TRUEPOS (when there is truth) per
 * scan, in the same shape as `rumbo sim --commands --log` writes (src/cli/sim-open.ts), so
 * every closed-loop run is also a dataset `rumbo slam` and `rumbo eval` read. Pure: the
 * records go to a sink you pass (a file writer in Node, an array in a Worker).
 */
import { wheelsToTwist } from '../core/drive.js';
import type { RobotParams } from '../core/params.js';
import type { Pose2 } from '../core/pose.js';
import type { CarmenRecord } from '../io/carmen/types.js';
import { robotStepRecords } from '../io/carmen/robot-records.js';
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
    const twist = wheelsToTwist(f.command, this.robot.wheelBase);
    const records = robotStepRecords({
      scan: f.scan,
      odometry: raw.odometryRaw,
      truth: raw.truthWorld,
      tv: twist.v,
      rv: twist.w,
      host: this.host,
    });
    for (const rec of records) this.emit(rec);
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
