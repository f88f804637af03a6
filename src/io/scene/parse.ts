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
import type { SceneError, SceneResult } from './errors.js';
/** More beams than this is a typo, not a sensor (and would cost memory per scan). */
const MAX_BEAMS = 100_000;
const LIDAR_MODELS = ['none', 'seed', 'realistic'] as const;
const ODOMETRY_MODELS = ['none', 'seed', 'motion'] as const;
const TOP_FIELDS = ['format', 'version', 'name', 'walls', 'start', 'goal', 'robot', 'lidar', 'noise', 'seed', 'rooms'];

type Obj = Record<string, unknown>;

function isObj(v: unknown): v is Obj {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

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
    const msg = (e as Error).message;
    const m = /at position (\d+)/.exec(msg);
    const pos = m ? Number(m[1]) : text.length;
    const { line, column } = lineCol(text, pos);
    const what = msg.replace(/\s*in JSON at position \d+.*$/, '').replace(/^JSON\.parse: /, '');
    return { ok: false, error: { path: '', message: `JSON syntax error at line ${line}, column ${column}: ${what}` } };
  }
}

class Checker {
  readonly errors: SceneError[] = [];

  err(path: string, message: string): void {
    this.errors.push({ path, message });
  }

  num(v: unknown, path: string): number | undefined {
    if (typeof v !== 'number' || !Number.isFinite(v)) {
      this.err(path, v === undefined ? 'missing' : 'expected a number');
      return undefined;
    }
    return v;
  }

  /** Validates a partial override of `defaults`: known keys, numbers, per-key rule. */
  params<T extends object>(
    v: unknown,
    path: string,
    defaults: Readonly<T>,
    rule: (key: string, value: number, path: string) => string | null,
    special: Record<string, (value: unknown, path: string) => unknown> = {},
  ): T {
    const out = { ...defaults } as Record<string, unknown>;
    if (v === undefined) return out as T;
    if (!isObj(v)) {
      this.err(path, 'expected an object');
      return out as T;
    }
    for (const [k, val] of Object.entries(v)) {
      const p = `${path}.${k}`;
      if (!(k in defaults)) {
        this.err(p, `unknown field (expected one of ${Object.keys(defaults).join(', ')})`);
        continue;
      }
      const sp = special[k];
      if (sp) {
        const r = sp(val, p);
        if (r !== undefined) out[k] = r;
        continue;
      }
      const n = this.num(val, p);
      if (n === undefined) continue;
      const problem = rule(k, n, p);
      if (problem) this.err(p, problem);
      else out[k] = n;
    }
    return out as T;
  }
}

const positive = (_k: string, v: number): string | null => (v > 0 ? null : 'must be positive');
const nonNegative = (v: number): string | null => (v >= 0 ? null : 'must not be negative');
const probability = (v: number): string | null => (v >= 0 && v <= 1 ? null : 'must be a probability in [0, 1]');

function robotRule(k: string, v: number): string | null {
  if (k === 'stepsPerRev' || k === 'microsteps') return Number.isInteger(v) && v > 0 ? null : 'must be a positive integer';
  return positive(k, v);
}

function lidarRule(k: string, v: number): string | null {
  if (k === 'beams') return Number.isInteger(v) && v > 0 && v <= MAX_BEAMS ? null : `must be an integer in 1..${MAX_BEAMS}`;
  if (k === 'rateHz') return positive(k, v);
  if (k === 'rangeMin') return nonNegative(v);
  if (k === 'rangeMax') return positive(k, v);
  return null; // mountYaw: any angle
}

function lidarNoiseRule(k: string, v: number): string | null {
  if (k === 'dropout' || k === 'maxRangeProb') return probability(v);
  return nonNegative(v);
}

function odometryNoiseRule(k: string, v: number): string | null {
  if (k === 'radiusBias' || k === 'baseBias') return v > -0.5 && v < 0.5 ? null : 'must be a relative error in (−0.5, 0.5)';
  return nonNegative(v);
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
      const n = c.num(x, `${p}[${k}]`);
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
  const x = c.num(v.x, `${path}.x`);
  const y = c.num(v.y, `${path}.y`);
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
  if (typeof o.name === 'string') return o.name;
  c.err('name', 'expected a string');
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
  const rooms: SceneRoom[] = [];
  v.forEach((r: unknown, i: number) => {
    const p = `rooms[${i}]`;
    if (!isObj(r)) return c.err(p, 'expected { "name": string, "x": m, "y": m }');
    for (const k of Object.keys(r)) if (k !== 'name' && k !== 'x' && k !== 'y') c.err(`${p}.${k}`, 'unknown field');
    if (typeof r.name !== 'string') c.err(`${p}.name`, r.name === undefined ? 'missing' : 'expected a string');
    const x = c.num(r.x, `${p}.x`);
    const y = c.num(r.y, `${p}.y`);
    if (typeof r.name === 'string' && x !== undefined && y !== undefined) rooms.push({ name: r.name, x, y });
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
 * Parses and validates a rumbo-scene v1, from JSON text or an already parsed value, and
 * fills the defaults (src/scene/defaults.ts, the same ones scenes written in code get).
 */
export function parseScene(input: string | unknown): SceneResult {
  let value: unknown = input;
  if (typeof input === 'string') {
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
  // Geometry checks need sound walls and robot size.
  if (walls.ok && robotOk) checkClearance(c, walls.walls, robot.bodyRadius, start, goal);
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
