import { LIDAR_BEAMS, MAX_COORDINATE_M } from '../../core/limits.js';
import type { Pose2 } from '../../core/pose.js';
import type { CarmenError, CarmenLaserTiming, CarmenRecord, CarmenStampInfo } from './types.js';

/** rumbo's PARAM for the beam timing of the laser records after it (CarmenLaserTiming). */
export const LASER_TIMING_PARAM = 'rumbo_laser_timing';

/**
 * Parses one line of a CARMEN log (no I/O). Field layouts follow CARMEN's logger:
 *   FLASER|RLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp host logger_timestamp
 *   ROBOTLASER1 laser_type start_angle fov angular_res max_range accuracy remission_mode
 *               n r1..rn m e1..em laser_x laser_y laser_theta robot_x robot_y robot_theta
 *               tv rv forward_safety_dist side_safety_dist turn_axis ipc_timestamp host logger_timestamp
 *   ODOM x y theta tv rv accel ipc_timestamp host logger_timestamp
 *   TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta ipc_timestamp host logger_timestamp
 *   PARAM name value [ipc_timestamp host logger_timestamp]
 *   (PARAM values may contain spaces; a trailing `host logger_timestamp` alone is accepted too.)
 * Lines starting with '#' are comments; any other message kind (NEFF, SYNC, …) is kept as OTHER.
 * The trailing host and logger timestamp may be missing in old logs: host is then '' and the
 * logger timestamp equals the ipc timestamp. The ipc timestamp itself is required.
 * Every number must be finite: a nan or inf pose, stamp or range (which some loggers print) is
 * refused with its line and field, so it never reaches SLAM (`rumbo slam --lenient` skips such
 * lines instead). Poses lie within ±MAX_COORDINATE_M and reading counts are at most
 * LIDAR_BEAMS.max (src/core/limits.ts): a SLAM map grows with the poses it is given.
 */

/** A parse failure carrying where it happened; its message reads `line 12: FLASER: field 'x': expected a number`. */
export class CarmenParseError extends Error {
  readonly error: CarmenError;
  constructor(e: CarmenError) {
    super(formatCarmenError(e));
    this.name = 'CarmenParseError';
    this.error = e;
  }
  get line(): number {
    return this.error.line;
  }
}

/** `line 12: FLASER: field 'x': expected a number, got 'abc'` (kind and field when known). */
export function formatCarmenError(e: CarmenError): string {
  const kind = e.kind === undefined ? '' : `${e.kind}: `;
  const field = e.field === undefined ? '' : `field '${e.field}': `;
  return `line ${e.line}: ${kind}${field}${e.message}`;
}

/** Reads whitespace-separated tokens of one line, failing with the line, kind and field name. */
class Fields {
  private i = 1;
  constructor(
    private readonly tokens: string[],
    private readonly line: number,
    private readonly kind: string,
  ) {}

  private fail(field: string, message: string): never {
    throw new CarmenParseError({ line: this.line, kind: this.kind, field, message });
  }

  get remaining(): number {
    return this.tokens.length - this.i;
  }

  token(field: string): string {
    const t = this.tokens[this.i];
    if (t === undefined) this.fail(field, 'missing (line ends early)');
    this.i++;
    return t;
  }

  number(field: string): number {
    const t = this.token(field);
    const v = parseNumber(t);
    if (v === undefined) this.fail(field, `expected a number, got '${clip(t)}'`);
    if (!Number.isFinite(v)) this.fail(field, `expected a finite number, got '${clip(t)}'`);
    return v;
  }

  count(field: string, max = LIDAR_BEAMS.max): number {
    const v = this.number(field);
    if (!Number.isInteger(v) || v < 0 || v > max) this.fail(field, `expected a count 0..${max}, got '${this.tokens[this.i - 1]}'`);
    return v;
  }

  floats(field: string, n: number): Float32Array {
    if (this.remaining < n) this.fail(`${field}[${this.remaining}]`, `missing: ${n} values announced, ${this.remaining} fields left`);
    const out = new Float32Array(n);
    for (let k = 0; k < n; k++) {
      const t = this.tokens[this.i++]!;
      const v = parseNumber(t);
      if (v === undefined) this.fail(`${field}[${k}]`, `expected a number, got '${clip(t)}'`);
      // Readings are float32: 1e300 is a finite double but an infinite reading.
      if (!Number.isFinite(Math.fround(v))) this.fail(`${field}[${k}]`, `expected a finite number, got '${clip(t)}'`);
      out[k] = v;
    }
    return out;
  }

  /** A position [m]: finite and within ±MAX_COORDINATE_M, like a scene's (SLAM maps grow with them). */
  coordinate(field: string): number {
    const v = this.number(field);
    if (Math.abs(v) > MAX_COORDINATE_M) this.fail(field, `${v} m is farther from the origin than rumbo takes (±${MAX_COORDINATE_M} m)`);
    return v;
  }

  pose(prefix: string): Pose2 {
    return { x: this.coordinate(`${prefix}x`), y: this.coordinate(`${prefix}y`), theta: this.number(`${prefix}theta`) };
  }

  stamps(): CarmenStampInfo {
    const stamp = this.number('ipc_timestamp');
    const host = this.remaining > 0 ? this.token('host') : '';
    const loggerStamp = this.remaining > 0 ? this.number('logger_timestamp') : stamp;
    this.end();
    return { stamp, host, loggerStamp };
  }

  end(): void {
    if (this.remaining > 0) this.fail(`extra[0]`, `unexpected extra fields from '${clip(this.tokens[this.i]!)}' (${this.remaining} too many)`);
  }
}

/** A token as quoted in a message: a line of garbage must still give a one-line message. */
function clip(t: string): string {
  const s = t.length > 40 ? `${t.slice(0, 40)}…` : t;
  // eslint-disable-next-line no-control-regex -- control characters are what is replaced
  return s.replace(/[\x00-\x1f\x7f]/g, '?');
}

/** Numbers as CARMEN writes them, plus nan/inf that some loggers emit. */
function parseNumber(t: string): number | undefined {
  const v = Number(t);
  if (!Number.isNaN(v) && t !== '') return v;
  const l = t.toLowerCase();
  if (l === 'nan' || l === '-nan') return NaN;
  if (l === 'inf' || l === '+inf') return Infinity;
  if (l === '-inf') return -Infinity;
  return undefined;
}

/**
 * Parses one log line (1-based `lineNo` for messages). Returns null for a blank line.
 * Throws CarmenParseError for a malformed line.
 */
export function parseCarmenLine(text: string, lineNo: number): CarmenRecord | null {
  const trimmed = text.trim();
  if (trimmed === '') return null;
  if (trimmed.startsWith('#')) return { type: 'COMMENT', text: trimmed.slice(1).replace(/^ /, '') };
  const tokens = trimmed.split(/\s+/);
  const kind = tokens[0]!;
  const f = new Fields(tokens, lineNo, kind);
  switch (kind) {
    case 'FLASER':
    case 'RLASER': {
      const n = f.count('num_readings');
      const ranges = f.floats('range', n);
      const laserPose = f.pose('');
      const odomPose = f.pose('odom_');
      return { type: kind, ranges, laserPose, odomPose, ...f.stamps() };
    }
    case 'ROBOTLASER1': {
      const laserType = f.number('laser_type');
      const startAngle = f.number('start_angle');
      const fov = f.number('field_of_view');
      const angularResolution = f.number('angular_resolution');
      const maxRange = f.number('maximum_range');
      const accuracy = f.number('accuracy');
      const remissionMode = f.number('remission_mode');
      const n = f.count('num_readings');
      const ranges = f.floats('range', n);
      const m = f.count('num_remissions');
      const remissions = f.floats('remission', m);
      const laserPose = f.pose('laser_pose_');
      const robotPose = f.pose('robot_pose_');
      const tv = f.number('tv');
      const rv = f.number('rv');
      const forwardSafetyDist = f.number('forward_safety_dist');
      const sideSafetyDist = f.number('side_safety_dist');
      const turnAxis = f.number('turn_axis');
      return {
        type: 'ROBOTLASER1', laserType, startAngle, fov, angularResolution, maxRange, accuracy, remissionMode,
        ranges, remissions, laserPose, robotPose, tv, rv, forwardSafetyDist, sideSafetyDist, turnAxis, ...f.stamps(),
      };
    }
    case 'ODOM': {
      const pose = f.pose('');
      const tv = f.number('tv');
      const rv = f.number('rv');
      const accel = f.number('accel');
      return { type: 'ODOM', pose, tv, rv, accel, ...f.stamps() };
    }
    case 'TRUEPOS': {
      const truePose = f.pose('true_');
      const odomPose = f.pose('odom_');
      return { type: 'TRUEPOS', truePose, odomPose, ...f.stamps() };
    }
    case 'PARAM': {
      // PARAM name value [ipc_timestamp] [host logger_timestamp]; values may contain spaces.
      // Some loggers write only `host logger_timestamp` after the value ("on nohost 0").
      const name = f.token('param_name');
      const rest = tokens.slice(2);
      const isNum = (t: string | undefined): boolean => t !== undefined && parseNumber(t) !== undefined;
      const k = rest.length;
      let rec: CarmenRecord;
      if (k >= 4 && isNum(rest[k - 3]) && !isNum(rest[k - 2]) && isNum(rest[k - 1])) {
        const stamp = parseNumber(rest[k - 3]!)!;
        rec = { type: 'PARAM', name, value: rest.slice(0, k - 3).join(' '), stamp, host: rest[k - 2]!, loggerStamp: parseNumber(rest[k - 1]!)! };
      } else if (k >= 3 && !isNum(rest[k - 2]) && isNum(rest[k - 1])) {
        const stamp = parseNumber(rest[k - 1]!)!;
        rec = { type: 'PARAM', name, value: rest.slice(0, k - 2).join(' '), stamp, host: rest[k - 2]!, loggerStamp: stamp };
      } else {
        if (k === 0) f.token('param_value');
        rec = { type: 'PARAM', name, value: rest.join(' ') };
      }
      if (name === LASER_TIMING_PARAM) laserTimingOf(rec.value, lineNo);
      return rec;
    }
    default:
      if (!/^[A-Za-z_][A-Za-z0-9_]*$/.test(kind)) {
        throw new CarmenParseError({ line: lineNo, field: 'message_name', message: `not a CARMEN message name: '${clip(kind)}'` });
      }
      return { type: 'OTHER', name: kind, fields: tokens.slice(1) };
  }
}

/**
 * The value of a `PARAM rumbo_laser_timing` line: `<time_increment> <scan_time>` [s], both
 * finite, scan_time ≥ 0 and |time_increment| ≤ 1 s. Throws a CarmenParseError naming the line
 * otherwise.
 */
export function laserTimingOf(value: string, lineNo: number): CarmenLaserTiming {
  const t = value.trim().split(/\s+/);
  const fail = (field: string, message: string): never => {
    throw new CarmenParseError({ line: lineNo, kind: 'PARAM', field, message });
  };
  if (t.length !== 2) fail('param_value', `${LASER_TIMING_PARAM} expects '<time_increment> <scan_time>', got '${value.slice(0, 40)}'`);
  const timeIncrement = parseNumber(t[0]!);
  const scanTime = parseNumber(t[1]!);
  if (timeIncrement === undefined || !Number.isFinite(timeIncrement)) fail('time_increment', `expected a number, got '${t[0]!.slice(0, 20)}'`);
  if (scanTime === undefined || !Number.isFinite(scanTime) || scanTime < 0) fail('scan_time', `expected a time ≥ 0 [s], got '${t[1]!.slice(0, 20)}'`);
  if (Math.abs(timeIncrement!) > 1) fail('time_increment', `|time_increment| of ${timeIncrement} s between two beams is not a laser`);
  return { timeIncrement: timeIncrement!, scanTime: scanTime! };
}
