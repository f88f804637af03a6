/**
 * Faults of a real robot's odometry and scan stream, applied per laser revolution to what the
 * robot reports (the simulator's samples, or the records of a log made by `rumbo log corrupt`).
 *
 * The smooth drift of a mis-calibrated drive lives in the noise models (`odometry-noise.ts`,
 * `io/carmen/corrupt.ts`); these are the discontinuous faults that real hardware adds on top and
 * that a smooth-drift benchmark never shows:
 * - stall and catch-up: the odometry report freezes for k scans (a serial link that stalls, a
 *   driver that drops messages) while the robot keeps moving, then reports the whole motion in
 *   one step — faster than the robot can drive;
 * - slip bursts: for a few scans the wheels report motion the scans do not show (a wheel spinning
 *   on a carpet edge: phantom travel and turn), or miss motion that happened (the robot pushed
 *   sideways or dragged);
 * - scan stream faults: a scan repeated with the previous revolution's ranges, a dropped scan,
 *   stamps that jitter, and stamps that go backwards by a few milliseconds;
 * - kidnap: the robot is picked up and put down elsewhere: the scans taken while it is carried
 *   are lost and the odometry sees none of that motion (wheels in the air).
 * "Rotation that lies" (turn scale error, rotation noise several times the translation noise) is
 * a drift-model setting, not a fault of the stream: see FAULT_PROFILES.
 *
 * Every class draws from its own seeded stream, so enabling one leaves the others' events alone.
 */
import { DEFAULT_ODOMETRY_NOISE, type OdometryNoise } from '../core/params.js';
import { between, compose, type Pose2 } from '../core/pose.js';
import { Rng } from '../core/rng.js';

export interface OdometryFaultParams {
  /** Probability per scan that the odometry report freezes (stall and catch-up). */
  stallRate: number;
  /** A stall lasts this many scans, uniform in [min, max]. */
  stallMinScans: number;
  stallMaxScans: number;
  /** Probability per scan that a slip burst starts. */
  slipRate: number;
  slipMinScans: number;
  slipMaxScans: number;
  /**
   * Size of a slip burst's error per scan [m]: phantom travel of a spinning wheel (with the turn
   * one spinning wheel implies over `slipWheelBase`), or unreported sideways/backward motion of a
   * pushed or dragged robot. Drawn uniform in [0.25, 1]·slipDistance per burst.
   */
  slipDistance: number;
  /** Lever [m] that turns a spinning wheel's phantom travel into phantom turn (a wheel base). */
  slipWheelBase: number;
  /** Probability per scan that the scan repeats the previous revolution's ranges. */
  repeatRate: number;
  /** Probability per scan that the scan is lost (the odometry still moves on). */
  dropRate: number;
  /** Gaussian jitter of the stamps [s, σ]. */
  stampJitter: number;
  /** Probability per scan that a stamp lies before the previous one. */
  stampBackRate: number;
  /** How far a backwards stamp goes back [s], uniform in (0, stampBack]. */
  stampBack: number;
  /** Probability per scan that the robot is picked up. */
  kidnapRate: number;
  /** The robot is carried until the odometry's own motion would have reached this [m] (or 20 scans). */
  kidnapDistance: number;
}

export const NO_FAULTS: Readonly<OdometryFaultParams> = Object.freeze({
  stallRate: 0,
  stallMinScans: 1,
  stallMaxScans: 6,
  slipRate: 0,
  slipMinScans: 1,
  slipMaxScans: 4,
  slipDistance: 0.1,
  slipWheelBase: 0.4,
  repeatRate: 0,
  dropRate: 0,
  stampJitter: 0,
  stampBackRate: 0,
  stampBack: 0.005,
  kidnapRate: 0,
  kidnapDistance: 1.5,
});

/** Drift-model settings a profile changes (see `io/carmen/corrupt.ts` and the simulator's noise). */
export interface DriftFaults {
  /** Rotation noise as a multiple of translation noise (real drives: several times). */
  rotationNoiseRatio?: number;
  /** Turn scale error magnitude: every rotation is scaled by 1 ± this (the sign is seeded). */
  turnScaleError?: number;
}

/**
 * The simulator's odometry noise with a profile's drift faults on it: rotation noise per radian
 * turned becomes `rotationNoiseRatio` × the translation noise per metre, and the believed wheel
 * base is off so that every turn is scaled by 1 + turnSign·turnScaleError. They act on the motion
 * model; any other model becomes the motion model with its defaults first (`switched`).
 */
/** Salt of the turn-error sign's draw: a stream of its own, so a run's other draws stay as they are. */
const TURN_SIGN_SALT = 0x2545f491;

/** The seeded sign of a simulated robot's turn-scale error (the same for a scene and a seed everywhere). */
export function turnSignFor(seed: number): 1 | -1 {
  return new Rng((seed ^ TURN_SIGN_SALT) >>> 0).chance(0.5) ? 1 : -1;
}

export function driftNoise(noise: OdometryNoise, drift: DriftFaults, turnSign: 1 | -1): { noise: OdometryNoise; switched: boolean } {
  if (drift.rotationNoiseRatio === undefined && drift.turnScaleError === undefined) return { noise, switched: false };
  const switched = noise.model !== 'motion';
  const out: OdometryNoise = switched ? { ...DEFAULT_ODOMETRY_NOISE } : { ...noise };
  if (drift.rotationNoiseRatio !== undefined) out.alpha1 = drift.rotationNoiseRatio * out.alpha3;
  // A turn integrates (dr − dl)/base: a base believed (1 + b) times too long scales it by 1/(1 + b).
  if (drift.turnScaleError !== undefined) out.baseBias = 1 / (1 + turnSign * drift.turnScaleError) - 1;
  return { noise: out, switched };
}

export interface FaultProfile {
  description: string;
  faults: Partial<OdometryFaultParams>;
  drift: DriftFaults;
}

/**
 * Named profiles. Each single-class profile is a harsh dose of that fault; `real` mixes every
 * class at the rate a cheap robot shows it (a few stalls and slips per thousand scans, a driver
 * that now and then repeats or loses a revolution, stamps off by milliseconds, a base that turns
 * 10 % more or less than it reports and whose rotation is far noisier than its travel).
 */
export const FAULT_PROFILES = {
  none: { description: 'no faults', faults: {}, drift: {} },
  stall: { description: 'odometry stalls for 1–6 scans, then catches up in one step', faults: { stallRate: 0.02 }, drift: {} },
  slip: { description: 'slip bursts: phantom wheel travel, unreported pushes', faults: { slipRate: 0.02 }, drift: {} },
  turn: { description: 'rotation that lies: ±10 % turn scale, rotation noise 5× translation noise', faults: {}, drift: { rotationNoiseRatio: 5, turnScaleError: 0.1 } },
  stream: {
    description: 'repeated and dropped scans, stamp jitter, stamps going backwards',
    faults: { repeatRate: 0.02, dropRate: 0.02, stampJitter: 0.002, stampBackRate: 0.01 },
    drift: {},
  },
  kidnap: { description: 'picked up and put down elsewhere (scans lost, odometry blind)', faults: { kidnapRate: 0.008 }, drift: {} },
  real: {
    description: 'a realistic mix of all but kidnap',
    faults: { stallRate: 0.006, slipRate: 0.005, repeatRate: 0.005, dropRate: 0.005, stampJitter: 0.001, stampBackRate: 0.003 },
    drift: { rotationNoiseRatio: 3, turnScaleError: 0.1 },
  },
} as const satisfies Record<string, FaultProfile>;

export type FaultProfileName = keyof typeof FAULT_PROFILES;
export const FAULT_PROFILE_NAMES = Object.keys(FAULT_PROFILES) as FaultProfileName[];

/** Combines profiles (later ones win where they set the same field). */
export function combineProfiles(names: readonly FaultProfileName[]): { faults: OdometryFaultParams; drift: DriftFaults } {
  const faults: OdometryFaultParams = { ...NO_FAULTS };
  const drift: DriftFaults = {};
  for (const n of names) {
    Object.assign(faults, FAULT_PROFILES[n].faults);
    Object.assign(drift, FAULT_PROFILES[n].drift);
  }
  return { faults, drift };
}

/** Checks ranges; returns the first problem as 'field: why', or null. */
export function validateFaults(f: OdometryFaultParams): string | null {
  const probs: (keyof OdometryFaultParams)[] = ['stallRate', 'slipRate', 'repeatRate', 'dropRate', 'stampBackRate', 'kidnapRate'];
  for (const k of probs) if (!(f[k] >= 0 && f[k] <= 1)) return `${k}: expected a probability in [0, 1], got ${f[k]}`;
  if (f.dropRate + f.kidnapRate >= 1) return `dropRate + kidnapRate: must be below 1 or no scan would ever arrive`;
  for (const [lo, hi] of [['stallMinScans', 'stallMaxScans'], ['slipMinScans', 'slipMaxScans']] as const) {
    if (!(Number.isInteger(f[lo]) && Number.isInteger(f[hi]) && f[lo] >= 1 && f[hi] >= f[lo] && f[hi] <= 1000)) {
      return `${lo}/${hi}: expected whole numbers 1 ≤ min ≤ max ≤ 1000, got ${f[lo]}–${f[hi]}`;
    }
  }
  const lengths: (keyof OdometryFaultParams)[] = ['slipDistance', 'stampJitter', 'stampBack', 'kidnapDistance'];
  for (const k of lengths) if (!(f[k] >= 0 && f[k] <= 100)) return `${k}: expected a number in [0, 100], got ${f[k]}`;
  if (!(f.slipWheelBase > 0 && f.slipWheelBase <= 10)) return `slipWheelBase: expected a number in (0, 10], got ${f.slipWheelBase}`;
  return null;
}

export function hasFaults(f: OdometryFaultParams): boolean {
  return f.stallRate > 0 || f.slipRate > 0 || f.repeatRate > 0 || f.dropRate > 0 || f.stampJitter > 0 || f.stampBackRate > 0 || f.kidnapRate > 0;
}

/** One revolution as the robot reports it. */
export interface OdometrySample {
  stamp: number;
  /** Cumulative odometry in the odom frame. */
  odom: Pose2;
  ranges: Float32Array;
}

export type FaultEvent = 'stall' | 'catch-up' | 'slip-spin' | 'slip-push' | 'repeat' | 'drop' | 'stamp-back' | 'kidnap' | 'put-down';

export interface FaultedSample extends OdometrySample {
  /** What was done to this sample (empty when it passed untouched). */
  events: FaultEvent[];
}

/** Counts of each fault event so far. */
export type FaultCounts = Record<FaultEvent, number>;

const IDENTITY: Readonly<Pose2> = Object.freeze({ x: 0, y: 0, theta: 0 });
/** A kidnap ends after this many lost scans even if the odometry barely moved. */
const KIDNAP_MAX_SCANS = 20;

export class OdometryFaultInjector {
  readonly params: OdometryFaultParams;
  readonly counts: FaultCounts = { stall: 0, 'catch-up': 0, 'slip-spin': 0, 'slip-push': 0, repeat: 0, drop: 0, 'stamp-back': 0, kidnap: 0, 'put-down': 0 };
  private readonly rStall: Rng;
  private readonly rSlip: Rng;
  private readonly rStream: Rng;
  private readonly rStamp: Rng;
  private readonly rKidnap: Rng;
  /** Last odometry given to next() (the truth of the odometry, before faults). */
  private lastIn: Pose2 | null = null;
  /** Last odometry reported. */
  private reported: Pose2 = { ...IDENTITY };
  /** Motion held back by a stall, reported at its end. */
  private held: Pose2 = { ...IDENTITY };
  private stallLeft = 0;
  private catchUp = false;
  private slipLeft = 0;
  private slipError: Pose2 = { ...IDENTITY };
  private slipKind: 'slip-spin' | 'slip-push' = 'slip-spin';
  private kidnapped = false;
  private kidnapTravel = 0;
  private kidnapScans = 0;
  private lastRanges: Float32Array | null = null;
  private lastStamp = -Infinity;

  constructor(params: Partial<OdometryFaultParams>, rng: Rng) {
    this.params = { ...NO_FAULTS, ...params };
    const bad = validateFaults(this.params);
    if (bad) throw new Error(`odometry faults: ${bad}`);
    this.rStall = rng.fork();
    this.rSlip = rng.fork();
    this.rStream = rng.fork();
    this.rStamp = rng.fork();
    this.rKidnap = rng.fork();
  }

  /**
   * The next revolution as the faulty robot reports it, or null when it never arrives (dropped,
   * or taken while the robot was carried). `sample.odom` is the odometry without these faults.
   */
  next(sample: OdometrySample): FaultedSample | null {
    const events: FaultEvent[] = [];
    // The report starts where the odometry starts: without a fault it is the odometry itself.
    if (!this.lastIn) this.reported = { ...sample.odom };
    let u = this.lastIn ? between(this.lastIn, sample.odom) : { ...IDENTITY };
    this.lastIn = { ...sample.odom };
    const carried = this.kidnap(u, events);
    if (carried === null) return null;
    u = this.slip(carried, events);
    this.stall(u, events);
    return this.stream(sample, events);
  }

  /** Kidnap: scans are lost while carried and the odometry sees none of the motion. Null while carried. */
  private kidnap(u: Pose2, events: FaultEvent[]): Pose2 | null {
    const p = this.params;
    if (this.kidnapped) {
      this.kidnapTravel += Math.hypot(u.x, u.y);
      this.kidnapScans++;
      if (this.kidnapTravel < p.kidnapDistance && this.kidnapScans < KIDNAP_MAX_SCANS) return null;
      this.kidnapped = false;
      events.push('put-down');
      this.counts['put-down']++;
      return { ...IDENTITY };
    }
    if (p.kidnapRate > 0 && this.rKidnap.chance(p.kidnapRate)) {
      this.kidnapped = true;
      this.kidnapTravel = Math.hypot(u.x, u.y);
      this.kidnapScans = 1;
      this.counts.kidnap++;
      return null;
    }
    return u;
  }

  /** Slip burst: an error added to each increment while it lasts. */
  private slip(u: Pose2, events: FaultEvent[]): Pose2 {
    const p = this.params;
    if (this.slipLeft === 0 && p.slipRate > 0 && this.rSlip.chance(p.slipRate)) {
      this.slipLeft = this.rSlip.int(p.slipMinScans, p.slipMaxScans);
      const size = p.slipDistance * this.rSlip.uniform(0.25, 1);
      if (this.rSlip.chance(0.5)) {
        // One wheel spins: phantom travel of half its arc, and the turn that arc implies.
        const side = this.rSlip.chance(0.5) ? 1 : -1;
        this.slipKind = 'slip-spin';
        this.slipError = { x: size / 2, y: 0, theta: (side * size) / p.slipWheelBase };
      } else {
        // Pushed sideways or shoved along: motion that happened, missing from the report.
        const dir = this.rSlip.uniform(-Math.PI, Math.PI);
        this.slipKind = 'slip-push';
        this.slipError = { x: -size * Math.abs(Math.cos(dir)), y: size * Math.sin(dir), theta: 0 };
      }
      this.counts[this.slipKind]++;
    }
    if (this.slipLeft === 0) return u;
    this.slipLeft--;
    events.push(this.slipKind);
    return compose(u, this.slipError);
  }

  /** Stall and catch-up: the report holds while the motion is kept back, then all of it at once. */
  private stall(u: Pose2, events: FaultEvent[]): void {
    const p = this.params;
    if (this.stallLeft > 0) {
      this.held = compose(this.held, u);
      this.stallLeft--;
      events.push('stall');
    } else if (this.catchUp) {
      this.reported = compose(this.reported, compose(this.held, u));
      this.held = { ...IDENTITY };
      this.catchUp = false;
      events.push('catch-up');
      this.counts['catch-up']++;
    } else if (p.stallRate > 0 && this.rStall.chance(p.stallRate)) {
      this.held = u;
      this.stallLeft = this.rStall.int(p.stallMinScans, p.stallMaxScans) - 1;
      this.catchUp = true;
      events.push('stall');
      this.counts.stall++;
    } else {
      this.reported = compose(this.reported, u);
    }
  }

  /** Scan stream: lost, repeated, mis-stamped. */
  private stream(sample: OdometrySample, events: FaultEvent[]): FaultedSample | null {
    const p = this.params;
    const drop = p.dropRate > 0 && this.rStream.chance(p.dropRate);
    const repeat = p.repeatRate > 0 && this.rStream.chance(p.repeatRate);
    if (drop) {
      this.counts.drop++;
      return null;
    }
    let ranges = sample.ranges;
    if (repeat && this.lastRanges) {
      ranges = this.lastRanges.slice();
      events.push('repeat');
      this.counts.repeat++;
    }
    this.lastRanges = ranges;
    let stamp = sample.stamp + (p.stampJitter > 0 ? this.rStamp.gaussian(0, p.stampJitter) : 0);
    if (p.stampBackRate > 0 && this.rStamp.chance(p.stampBackRate) && Number.isFinite(this.lastStamp)) {
      stamp = this.lastStamp - this.rStamp.uniform(1e-4, Math.max(1e-4, p.stampBack));
      events.push('stamp-back');
      this.counts['stamp-back']++;
    }
    this.lastStamp = stamp;
    return { stamp, odom: { ...this.reported }, ranges, events };
  }
}
