/**
 * Assembles XV-11 frames into one 360-beam Scan per turn, in the robot frame (REP-103:
 * counter-clockwise from +x). The sensor numbers its degrees in its own direction of
 * rotation: the XV-11 turns clockwise seen from above (NXV11 wiki), reports differ for the
 * LDS02RR, so the direction is an option, clockwise by default. Sensor degree d lands at
 * robot angle `mountYaw − d°` (cw) or `mountYaw + d°` (ccw), so no resampling is needed.
 *
 * Beams are laid out so that their times are linear in the index (the Scan contract,
 * src/core/types.ts): ccw, beam i is degree i (angleMin = mountYaw, timeIncrement > 0); cw,
 * beam i is degree 359 − i (angleMin = mountYaw + 1°, timeIncrement < 0: beam 0 is the
 * degree measured last). The per-degree time comes from the frames' arrival times (a
 * least-squares line through stamp against frame index, which averages out the 3-frame
 * batches of the link): a sensor that measures a turn over 0.2 s reports 0.2 s of frames, and
 * a turn that arrives at once (the virtual Due measures it at one instant) comes out
 * instantaneous. The stamp is the fitted time of degree 359, the end of the turn.
 */
import type { Scan } from '../../core/types.js';
import { XV11_FRAMES_PER_REV, XV11_INDEX_MIN } from './frame.js';

export type Xv11Direction = 'cw' | 'ccw';

export interface RevolutionOptions {
  /** Sensor rotation seen from above; 'cw' for the XV-11. */
  direction: Xv11Direction;
  /** Yaw of the sensor's degree 0 in the robot frame [rad]. */
  mountYaw: number;
  /** Readings closer than this are dropped (NaN) [m]. */
  rangeMin: number;
  /** Readings farther than this are dropped (NaN) [m]. */
  rangeMax: number;
  /** Turns with fewer frames than this are not emitted (counted in droppedRevolutions). */
  minFrames: number;
}

export const DEFAULT_REVOLUTION: Readonly<RevolutionOptions> = Object.freeze({
  direction: 'cw',
  mountYaw: 0,
  // The Roborock LDS is specified for 0.15–6 m (DESIGN.md defaults).
  rangeMin: 0.15,
  rangeMax: 6,
  // Half a turn: less than that is a start-up fragment or a long gap, not a scan.
  minFrames: 45,
});

export interface Revolution {
  /** Stamped with the (fitted) time of the turn's last degree, with its beams' times. */
  scan: Scan;
  /** Time of the turn's first frame [s] (the real LDS measures the turn over this span). */
  firstStamp: number;
  /** Mean of the frames' reported speeds [rpm]. */
  rpm: number;
  /** Frames received of the 90. */
  frames: number;
  /** Valid readings in the scan. */
  readings: number;
  /** Readings flagged invalid or out of range (NaN in the scan; missing frames excluded). */
  invalidReadings: number;
}

export interface RevolutionStats {
  revolutions: number;
  droppedRevolutions: number;
  readings: number;
  invalidReadings: number;
}

/** The sensor's degree (0..359) of beam `beam` of the Scan (its own inverse). */
export function beamToSensorDegree(beam: number, direction: Xv11Direction): number {
  return direction === 'cw' ? 359 - beam : beam;
}

/** More time per frame than this many times the reported speed's is not the sensor's timing (a stalled link). */
const MAX_FRAME_TIME_RATIO = 1.5;

export class RevolutionAssembler {
  private readonly opts: RevolutionOptions;
  private ranges = new Float32Array(360).fill(NaN);
  private seen = new Uint8Array(XV11_FRAMES_PER_REV);
  private frames = 0;
  private rpmSum = 0;
  private valid = 0;
  private invalid = 0;
  private lastIndex = -1;
  private firstStamp = 0;
  private lastStamp = 0;
  /** Least-squares sums of (frame index, stamp − firstStamp) over the turn's frames. */
  private fit = { n: 0, f: 0, t: 0, ff: 0, ft: 0 };
  readonly stats: RevolutionStats = { revolutions: 0, droppedRevolutions: 0, readings: 0, invalidReadings: 0 };

  constructor(
    private readonly onRevolution: (rev: Revolution) => void,
    opts: Partial<RevolutionOptions> = {},
  ) {
    this.opts = { ...DEFAULT_REVOLUTION, ...opts };
  }

  /** Adds one valid 22-byte frame received at `stamp` [s]. */
  push(frame: Uint8Array, stamp: number): void {
    const index = frame[1]! - XV11_INDEX_MIN;
    // A turn ends when the index goes back (or repeats): the sensor started a new one.
    if (this.frames > 0 && index <= this.lastIndex) this.flush();
    this.lastIndex = index;
    this.lastStamp = stamp;
    if (this.seen[index]) return;
    this.seen[index] = 1;
    if (this.frames === 0) this.firstStamp = stamp;
    this.frames++;
    const fit = this.fit;
    const t = stamp - this.firstStamp;
    fit.n++;
    fit.f += index;
    fit.t += t;
    fit.ff += index * index;
    fit.ft += index * t;
    this.rpmSum += (frame[2]! | (frame[3]! << 8)) / 64;
    const { direction, rangeMin, rangeMax } = this.opts;
    for (let k = 0; k < 4; k++) {
      const o = 4 + 4 * k;
      const b1 = frame[o + 1]!;
      const m = (frame[o]! | ((b1 & 0x3f) << 8)) / 1000;
      const deg = 4 * index + k;
      const beam = direction === 'cw' ? 359 - deg : deg;
      if ((b1 & 0x80) !== 0 || m < rangeMin || m > rangeMax) {
        this.invalid++;
        this.ranges[beam] = NaN;
      } else {
        this.valid++;
        this.ranges[beam] = m;
      }
    }
    if (index === XV11_FRAMES_PER_REV - 1) this.flush();
  }

  /**
   * Time per degree [s] from the line through the frames' stamps, bounded by the reported
   * speed, and the line's time at the end of the last frame (degree 359).
   */
  private timing(): { stamp: number; perDegree: number } {
    const { n, f, t, ff, ft } = this.fit;
    const den = n * ff - f * f;
    let perFrame = n > 1 && den > 0 ? (n * ft - f * t) / den : 0;
    const nominal = this.rpmSum > 0 ? 60 / ((this.rpmSum / this.frames) * XV11_FRAMES_PER_REV) : Infinity;
    // Frames that arrived together were measured together (as far as anyone can tell).
    if (!(perFrame > 0)) return { stamp: this.lastStamp, perDegree: 0 };
    if (perFrame > MAX_FRAME_TIME_RATIO * nominal) perFrame = nominal;
    const at0 = n > 0 ? (t - perFrame * f) / n : 0;
    return { stamp: this.firstStamp + at0 + perFrame * (XV11_FRAMES_PER_REV - 1), perDegree: perFrame / 4 };
  }

  /** Emits the turn in progress (if it has enough frames) and starts a new one. */
  flush(): void {
    if (this.frames === 0) return;
    if (this.frames >= this.opts.minFrames) {
      const cw = this.opts.direction === 'cw';
      const yaw = this.opts.mountYaw + (cw ? Math.PI / 180 : 0);
      const { stamp, perDegree } = this.timing();
      const rev: Revolution = {
        scan: {
          stamp,
          angleMin: Math.atan2(Math.sin(yaw), Math.cos(yaw)),
          angleIncrement: (2 * Math.PI) / 360,
          rangeMin: this.opts.rangeMin,
          rangeMax: this.opts.rangeMax,
          ranges: this.ranges,
          timeIncrement: cw && perDegree > 0 ? -perDegree : perDegree,
          scanTime: this.rpmSum > 0 ? (60 * this.frames) / this.rpmSum : perDegree * 360,
        },
        firstStamp: this.firstStamp,
        rpm: this.rpmSum / this.frames,
        frames: this.frames,
        readings: this.valid,
        invalidReadings: this.invalid,
      };
      this.stats.revolutions++;
      this.stats.readings += this.valid;
      this.stats.invalidReadings += this.invalid;
      this.ranges = new Float32Array(360).fill(NaN);
      this.onRevolution(rev);
    } else {
      this.stats.droppedRevolutions++;
      this.ranges.fill(NaN);
    }
    this.seen.fill(0);
    this.fit = { n: 0, f: 0, t: 0, ff: 0, ft: 0 };
    this.frames = 0;
    this.rpmSum = 0;
    this.valid = 0;
    this.invalid = 0;
    this.lastIndex = -1;
  }
}
