/**
 * What rumbo accepts from a user, stated once. Every file, scene, log and option whose size or
 * value would make the core allocate or loop in proportion to a number somebody typed is
 * checked against these at the edge (the parsers, the command line, the app), with a message
 * that names the limit and the value. docs/limits.md lists them; tests/limits-doc.test.ts keeps
 * that page and this file in step.
 *
 * The numbers are far beyond what the robot and the datasets need (a 6 m LDS on a 0.3 m/s
 * robot; the shared logs are 1–10 MB with 180–360 beams), and low enough that the worst input
 * inside them still runs in seconds and well under a gigabyte.
 */

/** An inclusive range of a number, and whether it must be a whole number. */
export interface Range {
  min: number;
  max: number;
  integer?: boolean;
}

/** `in 1..50` / `an integer in 1..20000`: the words every range message uses. */
export function describeRange(r: Range): string {
  return `${r.integer ? 'an integer' : 'a number'} in ${r.min}..${r.max}`;
}

export function inRange(v: number, r: Range): boolean {
  return Number.isFinite(v) && v >= r.min && v <= r.max && (!r.integer || Number.isInteger(v));
}

// ───────────────────────────── scenes ─────────────────────────────

/**
 * |x| and |y| of every wall end, the start, the goal and the rooms [m]. Doubles are exact to
 * ~1e-11 m here, and three.js's float32 vertices to ~1 cm: a map in a local frame fits, a
 * wall at 1e18 does not.
 */
export const MAX_COORDINATE_M = 100_000;
/**
 * Side of the box holding the walls, the start and the goal [m]. A campus of buildings fits;
 * the planners' grids and the reference shortest path stay within memory at this size.
 */
export const MAX_SCENE_EXTENT_M = 1000;
/**
 * Walls in a scene. A 200 m × 200 m building traced from a 5 cm map is ~19 000 and the app
 * draws it at ~15 frames a second (measured under load); a ROS map that traces into more
 * (clutter, noise) is refused with a hint to crop or coarsen it.
 */
export const MAX_WALLS = 50_000;
/** Labelled rooms in a scene. */
export const MAX_ROOMS = 1000;
/** Characters of a scene's or a room's name. */
export const MAX_NAME_CHARS = 200;
/** Beams per laser revolution, in a scene or a log line (each costs memory in every scan kept). */
export const LIDAR_BEAMS: Range = { min: 1, max: 20_000, integer: true };
/**
 * LDS revolutions per second [Hz]. The simulator steps at 100 Hz, so faster than 50 Hz would
 * scan twice in one tick; slower than 1 Hz, the Pilot would decide once a second or less.
 */
export const LIDAR_RATE_HZ: Range = { min: 1, max: 50 };
/** The LDS's maximum range [m] (the XV-11 reaches 6 m, a SICK LMS 80 m). */
export const LIDAR_RANGE_M: Range = { min: 0.1, max: 100 };

/** The robot's body and drive (src/core/params.ts RobotParams): a toy car to a warehouse cart. */
export const ROBOT_RANGES: Readonly<Record<string, Range>> = Object.freeze({
  wheelRadius: { min: 0.005, max: 1 },
  wheelBase: { min: 0.02, max: 10 },
  bodyRadius: { min: 0.02, max: 5 },
  maxWheelSpeed: { min: 0.01, max: 10 },
  maxWheelAccel: { min: 0.01, max: 100 },
  stepsPerRev: { min: 1, max: 10_000, integer: true },
  microsteps: { min: 1, max: 256, integer: true },
});

/** Simulated time of one run, `--max-seconds` and a command's `t` [s]: one day. */
export const MAX_SIM_SECONDS = 86_400;

// ───────────────────────────── files ─────────────────────────────

/** A scene file, a commands file, a scene in a link or dropped on the app [bytes]. */
export const MAX_SCENE_FILE_BYTES = 16 * 1024 * 1024;
/** A trajectory file for `rumbo eval --est` (TSV or TUM) [bytes]: about 5 million poses. */
export const MAX_TRAJECTORY_FILE_BYTES = 512 * 1024 * 1024;
/** A raw LDS capture for `rumbo lds decode` [bytes]: 6 hours at 115200 baud. */
export const MAX_CAPTURE_BYTES = 256 * 1024 * 1024;

// ───────────────────────────── logs ─────────────────────────────

/** One line of a CARMEN log [characters]: a 20 000-beam ROBOTLASER1 with remissions is ~400 000. */
export const MAX_LOG_LINE_CHARS = 1024 * 1024;
/**
 * A gzipped log may inflate to at most this many times the compressed bytes read so far,
 * once it has inflated past MIN_INFLATE_CHECK_BYTES. Real logs inflate 4–6×, a noise-free
 * simulated robot standing still ~90×; a gigabyte of zeros or newlines 230–1000×: such a file
 * is refused in a second instead of read for minutes.
 */
export const MAX_INFLATE_RATIO = 200;
export const MIN_INFLATE_CHECK_BYTES = 16 * 1024 * 1024;
/** A log opened in the app, which holds the file and every scan for the timeline [bytes]. */
export const MAX_APP_LOG_BYTES = 512 * 1024 * 1024;
/** Laser readings the app holds for a replayed log (scans × beams): 200 MB of ranges. */
export const MAX_APP_LOG_READINGS = 50_000_000;

// ───────────────────────────── links ─────────────────────────────

/** Characters of a `#run=` link the app decodes (browsers cut URLs at about 2 MB). */
export const MAX_LINK_CHARS = 2 * 1024 * 1024;
/** What a link's scene may inflate to [bytes]: a scene file's limit. */
export const MAX_LINK_INFLATED_BYTES = MAX_SCENE_FILE_BYTES;
