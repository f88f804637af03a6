/**
 * rumbo-scene v1 (DESIGN.md "File formats"): parse, validate, fill defaults, serialize.
 * Pure: no file access (src/io/scene/load-node.ts reads files for the CLI).
 *
 * Errors name where and what, as JSON paths: `walls[3][2]: expected a number`,
 * `start: inside wall 12`, `version 99 is not supported`. Unknown fields are errors too, so
 * a typo (`"robto"`) is never silently replaced by a default.
 */
import {
  DEFAULT_LIDAR,
  DEFAULT_LIDAR_NOISE,
  DEFAULT_ODOMETRY_NOISE,
  DEFAULT_ROBOT,
  type LidarNoise,
  type LidarParams,
  type NoiseParams,
  type OdometryNoise,
  type RobotParams,
} from '../../core/params.js';
import type { Point2, Pose2 } from '../../core/pose.js';
import { pointSegmentDistance } from '../../core/segment.js';
import { DEFAULT_SCENE_NAME, DEFAULT_SCENE_SEED, makeScene, SCENE_FORMAT, SCENE_VERSION } from '../../scene/defaults.js';
import type { Scene, SceneRoom, Wall } from '../../scene/types.js';
import { MAX_NAME_CHARS, MAX_ROOMS, MAX_SCENE_EXTENT_M, MAX_SCENE_FILE_BYTES, MAX_WALLS } from '../../core/limits.js';
import type { SceneError, SceneResult } from './errors.js';
import { Checker, isObj, lidarNoiseRule, lidarRule, odometryNoiseRule, robotRule, type Obj } from './checker.js';

const LIDAR_MODELS = ['none', 'seed', 'realistic'] as const;
const ODOMETRY_MODELS = ['none', 'seed', 'motion'] as const;
const TOP_FIELDS = ['format', 'version', 'name', 'walls', 'start', 'goal', 'robot', 'lidar', 'noise', 'seed', 'rooms'];

/** Line and column (1-based) of a character offset. */
function lineCol(text: string, pos: number): { line: number; column: number } {
  let line = 1;
  let last = -1;
  for (let i = 0; i < pos && i < text.length; i++) {
    if (text.charCodeAt(i) === 10) {
      line++;
      last = i;
    }
  }
  return { line, column: pos - last };
}

/** JSON.parse with errors that say line and column. */
export function parseJsonText(text: string): { ok: true; value: unknown } | { ok: false; error: SceneError } {
  try {
    return { ok: true, value: JSON.parse(text) };
  } catch (e) {
    // V8 parses nested arrays recursively: a deep enough nest overflows the stack, not the syntax.
    if (!(e instanceof SyntaxError)) return { ok: false, error: { path: '', message: 'JSON nested too deeply to be a scene' } };
    const msg = (e as Error).message;
    // V8 says "… in JSON at position N"; Firefox "JSON.parse: … at line L column C of the JSON data".
    const m = /at position (\d+)/.exec(msg);
    const lc = m ? null : /at line (\d+) column (\d+) of the JSON data/.exec(msg);
    const { line, column } = lc ? { line: Number(lc[1]), column: Number(lc[2]) } : lineCol(text, m ? Number(m[1]) : text.length);
    const what = msg
      .replace(/\s*in JSON at position \d+.*$/, '')
      .replace(/\s*at line \d+ column \d+ of the JSON data$/, '')
      .replace(/^JSON\.parse: /, '');
    return { ok: false, error: { path: '', message: `JSON syntax error at line ${line}, column ${column}: ${what}` } };
  }
}

function modelField(c: Checker, models: readonly string[]) {
  return (v: unknown, path: string): unknown => {
    if (typeof v !== 'string') {
      c.err(path, 'expected a string');
      return undefined;
    }
    if (!models.includes(v)) {
      c.err(path, `unknown noise model '${v}' (expected ${models.slice(0, -1).join(', ')} or ${models[models.length - 1]})`);
      return undefined;
    }
    return v;
  };
}

/** walls: an array of [x1, y1, x2, y2], none of zero length; ok false if any is unusable. */
function parseWalls(c: Checker, v: unknown): { walls: Wall[]; ok: boolean } {
  const walls: Wall[] = [];
  if (v === undefined) {
    c.err('walls', 'missing');
    return { walls, ok: false };
  }
  if (!Array.isArray(v)) {
    c.err('walls', 'expected an array of [x1, y1, x2, y2]');
    return { walls, ok: false };
  }
  if (v.length > MAX_WALLS) {
    c.err('walls', `${v.length} walls, more than rumbo takes (${MAX_WALLS})`);
    return { walls, ok: false };
  }
  let ok = true;
  v.forEach((w: unknown, i: number) => {
    const p = `walls[${i}]`;
    if (!Array.isArray(w) || w.length !== 4) {
      c.err(p, `expected [x1, y1, x2, y2]${Array.isArray(w) ? `, got ${w.length} numbers` : ''}`);
      ok = false;
      return;
    }
    const nums: number[] = [];
    w.forEach((x: unknown, k: number) => {
      const n = c.coordinate(x, `${p}[${k}]`);
      if (n === undefined) ok = false;
      else nums.push(n);
    });
    if (nums.length !== 4) return;
    if (nums[0] === nums[2] && nums[1] === nums[3]) {
      c.err(p, 'zero-length wall (both ends are the same point)');
      ok = false;
      return;
    }
    walls.push(nums as Wall);
  });
  return { walls, ok };
}

/** start (x, y, optional theta) or goal (x, y). */
function parsePoint(c: Checker, v: unknown, path: string, withTheta: boolean): Pose2 | undefined {
  if (v === undefined) {
    c.err(path, 'missing');
    return undefined;
  }
  if (!isObj(v)) {
    c.err(path, withTheta ? 'expected { "x": m, "y": m, "theta": rad }' : 'expected { "x": m, "y": m }');
    return undefined;
  }
  for (const k of Object.keys(v)) if (k !== 'x' && k !== 'y' && !(withTheta && k === 'theta')) c.err(`${path}.${k}`, 'unknown field');
  const x = c.coordinate(v.x, `${path}.x`);
  const y = c.coordinate(v.y, `${path}.y`);
  const theta = withTheta && v.theta !== undefined ? c.num(v.theta, `${path}.theta`) : 0;
  if (x === undefined || y === undefined || theta === undefined) return undefined;
  return { x, y, theta };
}

/** format, version and name. */
function parseHeader(c: Checker, o: Obj): string {
  for (const k of Object.keys(o)) if (!TOP_FIELDS.includes(k)) c.err(k, 'unknown field');
  if (o.format !== undefined && o.format !== SCENE_FORMAT) c.err('format', `expected "${SCENE_FORMAT}", got ${JSON.stringify(o.format)}`);
  if (o.version !== undefined) {
    if (typeof o.version !== 'number') c.err('version', 'expected a number');
    else if (o.version !== SCENE_VERSION) c.err('', `version ${o.version} is not supported (this rumbo reads version ${SCENE_VERSION})`);
  }
  if (o.name === undefined) return DEFAULT_SCENE_NAME;
  if (typeof o.name === 'string' && o.name.length > MAX_NAME_CHARS) c.err('name', `${o.name.length} characters, more than ${MAX_NAME_CHARS}`);
  else if (typeof o.name === 'string') return o.name;
  else c.err('name', 'expected a string');
  return DEFAULT_SCENE_NAME;
}

/** robot, lidar and noise: partial overrides of the defaults; robotOk says robot.bodyRadius is usable. */
function parseModels(c: Checker, o: Obj): { robot: RobotParams; robotOk: boolean; lidar: LidarParams; noise: NoiseParams } {
  const robotErrors = c.errors.length;
  const robot = c.params<RobotParams>(o.robot, 'robot', DEFAULT_ROBOT, robotRule);
  const robotOk = c.errors.length === robotErrors;
  const lidarErrors = c.errors.length;
  const lidar = c.params<LidarParams>(o.lidar, 'lidar', DEFAULT_LIDAR, lidarRule);
  if (c.errors.length === lidarErrors && lidar.rangeMax <= lidar.rangeMin) c.err('lidar.rangeMax', `must be greater than rangeMin (${lidar.rangeMin} m)`);

  let lidarNoise: LidarNoise = { ...DEFAULT_LIDAR_NOISE };
  let odometryNoise: OdometryNoise = { ...DEFAULT_ODOMETRY_NOISE };
  if (o.noise !== undefined) {
    if (!isObj(o.noise)) c.err('noise', 'expected an object { "lidar": {…}, "odometry": {…} }');
    else {
      for (const k of Object.keys(o.noise)) if (k !== 'lidar' && k !== 'odometry') c.err(`noise.${k}`, 'unknown field (expected lidar or odometry)');
      lidarNoise = c.params<LidarNoise>(o.noise.lidar, 'noise.lidar', DEFAULT_LIDAR_NOISE, lidarNoiseRule, {
        model: modelField(c, LIDAR_MODELS),
      });
      odometryNoise = c.params<OdometryNoise>(o.noise.odometry, 'noise.odometry', DEFAULT_ODOMETRY_NOISE, odometryNoiseRule, {
        model: modelField(c, ODOMETRY_MODELS),
      });
    }
  }
  return { robot, robotOk, lidar, noise: { lidar: lidarNoise, odometry: odometryNoise } };
}

function parseSeed(c: Checker, v: unknown): number {
  if (v === undefined) return DEFAULT_SCENE_SEED;
  const s = c.num(v, 'seed');
  if (s === undefined) return DEFAULT_SCENE_SEED;
  if (Number.isInteger(s) && s >= 0 && s <= 0xffffffff) return s;
  c.err('seed', 'must be an integer in 0..4294967295');
  return DEFAULT_SCENE_SEED;
}

function parseRooms(c: Checker, v: unknown): SceneRoom[] | undefined {
  if (v === undefined) return undefined;
  if (!Array.isArray(v)) {
    c.err('rooms', 'expected an array of { "name", "x", "y" }');
    return undefined;
  }
  if (v.length > MAX_ROOMS) {
    c.err('rooms', `${v.length} rooms, more than rumbo takes (${MAX_ROOMS})`);
    return undefined;
  }
  const rooms: SceneRoom[] = [];
  v.forEach((r: unknown, i: number) => {
    const p = `rooms[${i}]`;
    if (!isObj(r)) return c.err(p, 'expected { "name": string, "x": m, "y": m }');
    for (const k of Object.keys(r)) if (k !== 'name' && k !== 'x' && k !== 'y') c.err(`${p}.${k}`, 'unknown field');
    if (typeof r.name !== 'string') c.err(`${p}.name`, r.name === undefined ? 'missing' : 'expected a string');
    else if (r.name.length > MAX_NAME_CHARS) c.err(`${p}.name`, `${r.name.length} characters, more than ${MAX_NAME_CHARS}`);
    const x = c.coordinate(r.x, `${p}.x`);
    const y = c.coordinate(r.y, `${p}.y`);
    if (typeof r.name === 'string' && r.name.length <= MAX_NAME_CHARS && x !== undefined && y !== undefined) rooms.push({ name: r.name, x, y });
  });
  return rooms;
}

/** The start and the goal must leave the robot's disc clear of every wall. */
function checkClearance(c: Checker, walls: Wall[], radius: number, start: Point2 | undefined, goal: Point2 | undefined): void {
  const clash = (p: Point2): number => walls.findIndex((w) => pointSegmentDistance({ x1: w[0], y1: w[1], x2: w[2], y2: w[3] }, p) < radius);
  if (start) {
    const i = clash(start);
    if (i >= 0) c.err('start', `inside wall ${i} (the robot's ${radius} m radius overlaps it)`);
  }
  if (goal) {
    const i = clash(goal);
    if (i >= 0) c.err('goal', `inside wall ${i} (closer than the robot's ${radius} m radius, unreachable)`);
  }
}

/**
 * The box holding the walls, the start and the goal must fit MAX_SCENE_EXTENT_M on a side:
 * the grids the planners and the metrics build grow with it. False when it does not.
 */
function checkExtent(c: Checker, walls: Wall[], start: Point2, goal: Point2): boolean {
  let minX = Math.min(start.x, goal.x);
  let maxX = Math.max(start.x, goal.x);
  let minY = Math.min(start.y, goal.y);
  let maxY = Math.max(start.y, goal.y);
  for (const w of walls) {
    minX = Math.min(minX, w[0], w[2]);
    maxX = Math.max(maxX, w[0], w[2]);
    minY = Math.min(minY, w[1], w[3]);
    maxY = Math.max(maxY, w[1], w[3]);
  }
  const w = maxX - minX;
  const h = maxY - minY;
  if (w <= MAX_SCENE_EXTENT_M && h <= MAX_SCENE_EXTENT_M) return true;
  const m = (x: number): string => (x >= 100 ? x.toFixed(0) : x.toFixed(1));
  c.err('', `the walls, start and goal span ${m(w)} m × ${m(h)} m; rumbo takes scenes up to ${MAX_SCENE_EXTENT_M} m on a side`);
  return false;
}

export interface ParseSceneOptions {
  /**
   * Check that the start and the goal leave the robot clear of every wall (default true).
   * The app's autosave turns it off: a scene saved mid-edit is still the user's work.
   */
  clearance?: boolean;
}

/**
 * Parses and validates a rumbo-scene v1, from JSON text or an already parsed value, and
 * fills the defaults (src/scene/defaults.ts, the same ones scenes written in code get).
 */
export function parseScene(input: string | unknown, options: ParseSceneOptions = {}): SceneResult {
  let value: unknown = input;
  if (typeof input === 'string') {
    if (input.length > MAX_SCENE_FILE_BYTES) return { ok: false, errors: [{ path: '', message: `${input.length} characters, more than a scene may have (${MAX_SCENE_FILE_BYTES})` }] };
    const j = parseJsonText(input);
    if (!j.ok) return { ok: false, errors: [j.error] };
    value = j.value;
  }
  if (!isObj(value)) return { ok: false, errors: [{ path: '', message: 'expected a JSON object (a rumbo-scene)' }] };
  const c = new Checker();
  const name = parseHeader(c, value);
  const walls = parseWalls(c, value.walls);
  const start = parsePoint(c, value.start, 'start', true);
  const goal = parsePoint(c, value.goal, 'goal', false);
  const { robot, robotOk, lidar, noise } = parseModels(c, value);
  const seed = parseSeed(c, value.seed);
  const rooms = parseRooms(c, value.rooms);
  // Geometry checks need sound walls and robot size; clearance, a scene that fits.
  const fits = walls.ok && start !== undefined && goal !== undefined ? checkExtent(c, walls.walls, start, goal) : false;
  if (fits && robotOk && options.clearance !== false) checkClearance(c, walls.walls, robot.bodyRadius, start, goal);
  if (c.errors.length > 0 || !start || !goal) return { ok: false, errors: c.errors };
  return { ok: true, scene: makeScene({ name, walls: walls.walls, start, goal, robot, lidar, noise, seed, ...(rooms ? { rooms } : {}) }) };
}

/**
 * A scene as rumbo-scene v1 JSON text, one wall per line, every field written out (so a
 * file records the exact parameters it ran with). parseScene(serializeScene(s)) equals s.
 */
export function serializeScene(scene: Scene): string {
  const { walls, ...rest } = scene;
  const head = {
    format: SCENE_FORMAT,
    version: SCENE_VERSION,
    name: rest.name,
    start: rest.start,
    goal: rest.goal,
    robot: rest.robot,
    lidar: rest.lidar,
    noise: rest.noise,
    seed: rest.seed,
    ...(rest.rooms ? { rooms: rest.rooms } : {}),
  };
  const body = JSON.stringify(head, null, 2);
  const wallLines = walls.map((w) => `    [${w.join(', ')}]`).join(',\n');
  // Insert "walls" after "name" for readability.
  return body.replace(/("name": .*,\n)/, `$1  "walls": [\n${wallLines}\n  ],\n`) + '\n';
}
