import type { Pose2 } from '../../core/pose.js';
import type { CarmenRecord, CarmenStampInfo } from './types.js';

/**
 * Writes CARMEN log lines (the inverse of parseCarmenLine). Doubles print in JavaScript's
 * shortest round-trip form; ranges and remissions (Float32) in the fewest digits that read back
 * to the same float32, so a read → write → read round trip is exact.
 *
 * Text that comes from users (a scene name in a comment, a PARAM value, a host) can never make
 * a second line or shift a field: line breaks and other control characters in a comment or a
 * PARAM value are written as `\n`-style escapes (tabs stay), whitespace inside a single-token field as `_`.
 */

/** One line's worth of free text: line breaks and other control characters (not tabs) escaped. */
export function escapeLogText(text: string): string {
  // eslint-disable-next-line no-control-regex -- control characters are what is replaced
  return text.replace(/[\x00-\x08\x0a-\x1f\x7f]/g, (c) => {
    if (c === '\n') return '\\n';
    if (c === '\r') return '\\r';
    return `\\u${c.charCodeAt(0).toString(16).padStart(4, '0')}`;
  });
}

/** A single whitespace-free token (a host, a PARAM name, an unknown record's field). */
function token(text: string): string {
  const t = escapeLogText(text).replace(/\s/g, '_');
  return t === '' ? '_' : t;
}

function num(v: number): string {
  if (Number.isNaN(v)) return 'nan';
  if (v === Infinity) return 'inf';
  if (v === -Infinity) return '-inf';
  return Object.is(v, -0) ? '-0' : String(v);
}

function f32(v: number): string {
  // Zeros too: toPrecision drops the sign of -0.
  if (!Number.isFinite(v) || v === 0) return num(v);
  for (let k = 3; k < 10; k++) {
    const s = Number(v.toPrecision(k));
    if (Math.fround(s) === v) return String(s);
  }
  return String(v);
}

function floats(a: Float32Array): string {
  const parts = new Array<string>(a.length);
  for (let i = 0; i < a.length; i++) parts[i] = f32(a[i]!);
  return parts.join(' ');
}

function pose(p: Pose2): string {
  return `${num(p.x)} ${num(p.y)} ${num(p.theta)}`;
}

function stamps(s: CarmenStampInfo): string {
  return `${num(s.stamp)} ${s.host === '' ? 'nohost' : token(s.host)} ${num(s.loggerStamp)}`;
}

/** One record as one log line, without the newline. */
export function formatCarmenRecord(rec: CarmenRecord): string {
  switch (rec.type) {
    case 'COMMENT':
      return rec.text === '' ? '#' : `# ${escapeLogText(rec.text)}`;
    case 'OTHER':
      return rec.fields.length ? `${token(rec.name)} ${rec.fields.map(token).join(' ')}` : token(rec.name);
    case 'PARAM': {
      const head = `PARAM ${token(rec.name)} ${escapeLogText(rec.value) || '_'}`;
      return rec.stamp === undefined ? head : `${head} ${stamps({ stamp: rec.stamp, host: rec.host ?? '', loggerStamp: rec.loggerStamp ?? rec.stamp })}`;
    }
    case 'ODOM':
      return `ODOM ${pose(rec.pose)} ${num(rec.tv)} ${num(rec.rv)} ${num(rec.accel)} ${stamps(rec)}`;
    case 'TRUEPOS':
      return `TRUEPOS ${pose(rec.truePose)} ${pose(rec.odomPose)} ${stamps(rec)}`;
    case 'FLASER':
    case 'RLASER':
      return `${rec.type} ${rec.ranges.length}${rec.ranges.length ? ' ' + floats(rec.ranges) : ''} ${pose(rec.laserPose)} ${pose(rec.odomPose)} ${stamps(rec)}`;
    case 'ROBOTLASER1': {
      const head = [rec.laserType, rec.startAngle, rec.fov, rec.angularResolution, rec.maxRange, rec.accuracy, rec.remissionMode].map(num).join(' ');
      const r = rec.ranges.length ? ` ${floats(rec.ranges)}` : '';
      const e = rec.remissions.length ? ` ${floats(rec.remissions)}` : '';
      const tail = [rec.tv, rec.rv, rec.forwardSafetyDist, rec.sideSafetyDist, rec.turnAxis].map(num).join(' ');
      return `ROBOTLASER1 ${head} ${rec.ranges.length}${r} ${rec.remissions.length}${e} ${pose(rec.laserPose)} ${pose(rec.robotPose)} ${tail} ${stamps(rec)}`;
    }
  }
}

/**
 * Streams records out as text, one line each, through `write` (awaited, so a slow sink applies
 * back-pressure). Lines are batched to keep the number of writes low on big logs.
 */
export async function writeCarmen(
  records: Iterable<CarmenRecord> | AsyncIterable<CarmenRecord>,
  write: (text: string) => void | Promise<void>,
  batchLines = 256,
): Promise<number> {
  let buf: string[] = [];
  let n = 0;
  for await (const rec of records) {
    buf.push(formatCarmenRecord(rec));
    n++;
    if (buf.length >= batchLines) {
      await write(buf.join('\n') + '\n');
      buf = [];
    }
  }
  if (buf.length) await write(buf.join('\n') + '\n');
  return n;
}
