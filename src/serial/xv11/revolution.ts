/**
 * Assembles XV-11 frames into one 360-beam Scan per turn, in the robot frame (REP-103:
 * counter-clockwise from +x). The sensor numbers its degrees in its own direction of
 * rotation: the XV-11 turns clockwise seen from above (NXV11 wiki), reports differ for the
 * LDS02RR, so the direction is an option, clockwise by default. Sensor degree d lands at
 * robot angle `mountYaw − d°` (cw) or `mountYaw + d°` (ccw), so no resampling is needed:
 * beam i of the Scan is at angleMin + i·1° with angleMin = mountYaw.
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
  /** Stamped with the time of the turn's last frame. */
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

/** Beam index in the Scan for the sensor's degree `deg` (0..359). */
export function beamToSensorDegree(beam: number, direction: Xv11Direction): number {
  return direction === 'cw' ? (360 - beam) % 360 : beam;
}

export class RevolutionAssembler {
  private readonly opts: RevolutionOptions;
  private ranges = new Float32Array(360).fill(NaN);
  private seen = new Uint8Array(XV11_FRAMES_PER_REV);
  private frames = 0;
  private rpmSum = 0;
  private valid = 0;
  private invalid = 0;
  private lastIndex = -1;
  private lastStamp = 0;
  private firstStamp = 0;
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
    this.rpmSum += (frame[2]! | (frame[3]! << 8)) / 64;
    const { direction, rangeMin, rangeMax } = this.opts;
    for (let k = 0; k < 4; k++) {
      const o = 4 + 4 * k;
      const b1 = frame[o + 1]!;
      const m = (frame[o]! | ((b1 & 0x3f) << 8)) / 1000;
      const deg = 4 * index + k;
      const beam = direction === 'cw' ? (360 - deg) % 360 : deg;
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

  /** Emits the turn in progress (if it has enough frames) and starts a new one. */
  flush(): void {
    if (this.frames === 0) return;
    if (this.frames >= this.opts.minFrames) {
      const a = Math.atan2(Math.sin(this.opts.mountYaw), Math.cos(this.opts.mountYaw));
      const rev: Revolution = {
        scan: {
          stamp: this.lastStamp,
          angleMin: a,
          angleIncrement: (2 * Math.PI) / 360,
          rangeMin: this.opts.rangeMin,
          rangeMax: this.opts.rangeMax,
          ranges: this.ranges,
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
    this.frames = 0;
    this.rpmSum = 0;
    this.valid = 0;
    this.invalid = 0;
    this.lastIndex = -1;
  }
}
