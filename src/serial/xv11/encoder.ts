/**
 * Encodes readings into real-format XV-11 frames: for tests, the VirtualDue and the
 * shared vectors. The inverse of the decoder and the revolution assembler.
 */
import {
  XV11_FRAME_BYTES,
  XV11_FRAMES_PER_REV,
  XV11_INDEX_MIN,
  XV11_MAX_DISTANCE_MM,
  XV11_START,
  xv11Checksum,
} from './frame.js';
import type { Scan } from '../../core/types.js';
import type { Xv11Direction } from './revolution.js';

export interface EncodeReading {
  /** Distance [mm], or NaN / negative for "no return" (the invalid flag is set). */
  distanceMm: number;
  strength?: number;
  strengthWarning?: boolean;
}

/** One frame: `index` 0..89, `rpm` [rpm], four readings. Writes into `out` at `offset`. */
export function encodeFrame(
  index: number,
  rpm: number,
  readings: readonly EncodeReading[],
  out: Uint8Array = new Uint8Array(XV11_FRAME_BYTES),
  offset = 0,
): Uint8Array {
  if (!(index >= 0 && index < XV11_FRAMES_PER_REV)) throw new RangeError(`xv11 frame index ${index} not in 0..89`);
  const speed = Math.max(0, Math.min(0xffff, Math.round(rpm * 64)));
  out[offset] = XV11_START;
  out[offset + 1] = XV11_INDEX_MIN + index;
  out[offset + 2] = speed & 0xff;
  out[offset + 3] = speed >> 8;
  for (let k = 0; k < 4; k++) {
    const r = readings[k];
    const o = offset + 4 + 4 * k;
    const d = r?.distanceMm ?? NaN;
    const invalid = !(d >= 0) || d > XV11_MAX_DISTANCE_MM;
    // An invalid reading carries an error code in byte 0 on real sensors; 0x35 is the
    // most common one (NXV11 wiki), strength 0.
    const mm = invalid ? 0x35 : Math.round(d);
    const strength = invalid ? 0 : Math.max(0, Math.min(0xffff, Math.round(r?.strength ?? 200)));
    out[o] = mm & 0xff;
    out[o + 1] = ((mm >> 8) & 0x3f) | (invalid ? 0x80 : 0) | (r?.strengthWarning ? 0x40 : 0);
    out[o + 2] = strength & 0xff;
    out[o + 3] = strength >> 8;
  }
  const sum = xv11Checksum(out, offset);
  out[offset + 20] = sum & 0xff;
  out[offset + 21] = sum >> 8;
  return out;
}

/**
 * A whole turn from a 360-beam Scan in the robot frame (CCW, beam i at angleMin + i·inc):
 * the sensor's degree d is mapped back through `direction` and `mountYaw` [rad], the
 * same mapping the RevolutionAssembler undoes. Ranges in metres; NaN → invalid.
 */
export function encodeRevolution(
  scan: Scan,
  rpm: number,
  opts: { direction?: Xv11Direction; mountYaw?: number } = {},
): Uint8Array {
  const out = new Uint8Array(XV11_FRAMES_PER_REV * XV11_FRAME_BYTES);
  const direction = opts.direction ?? 'cw';
  const mountYaw = opts.mountYaw ?? 0;
  const readings: EncodeReading[] = [{ distanceMm: 0 }, { distanceMm: 0 }, { distanceMm: 0 }, { distanceMm: 0 }];
  const n = scan.ranges.length;
  for (let f = 0; f < XV11_FRAMES_PER_REV; f++) {
    for (let k = 0; k < 4; k++) {
      const deg = 4 * f + k;
      // Robot-frame angle of sensor degree `deg`, then the nearest scan beam.
      const beamAngle = sensorDegreeToAngle(deg, direction, mountYaw);
      let i = Math.round((beamAngle - scan.angleMin) / scan.angleIncrement);
      i = ((i % n) + n) % n;
      const r = scan.ranges[i]!;
      readings[k]!.distanceMm = Number.isFinite(r) && r >= scan.rangeMin && r <= scan.rangeMax ? r * 1000 : NaN;
    }
    encodeFrame(f, rpm, readings, out, f * XV11_FRAME_BYTES);
  }
  return out;
}

/** Robot-frame angle [rad] of the sensor's degree `deg`. */
export function sensorDegreeToAngle(deg: number, direction: Xv11Direction, mountYaw: number): number {
  const a = (direction === 'cw' ? -deg : deg) * (Math.PI / 180) + mountYaw;
  return Math.atan2(Math.sin(a), Math.cos(a));
}
