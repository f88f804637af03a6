/**
 * Fuzz: random and mutated scenes through the parser, and the scenes it accepts through the
 * wall index and the reference shortest path. Never a throw, never a scene outside the limits,
 * and the work on an accepted scene stays bounded.
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { LIDAR_BEAMS, LIDAR_RATE_HZ, MAX_COORDINATE_M, MAX_SCENE_EXTENT_M, MAX_WALLS } from '../../src/core/limits.js';
import { parseScene } from '../../src/io/scene/parse.js';
import { formatSceneError } from '../../src/io/scene/errors.js';
import { getPreset } from '../../src/scene/presets.js';
import type { Scene } from '../../src/scene/types.js';
import { MAX_SHORTEST_CELLS, shortestPath } from '../../src/pilot/shortest.js';
import { CELLS_PER_WALL } from '../../src/sim/wall-index.js';
import { World } from '../../src/sim/world.js';
import { budget, isOneLine } from './budget.js';

/** Numbers a hostile file would hold: extremes, signs, tiny and huge. */
const nasty = fc.oneof(
  fc.constantFrom(0, -0, 1e308, -1e308, 1e18, -1e18, 5e-324, 1e-300, 1e300, 0.001, 1e6, 100_001, 999.9, -1),
  fc.double({ noNaN: true, noDefaultInfinity: true }),
  fc.integer({ min: -2000, max: 2000 }),
);
const anyJson = fc.jsonValue({ maxDepth: 4 });

type Path = (string | number)[];

/** Every path to a leaf of a JSON value (objects and arrays), for mutations. */
function leaves(v: unknown, at: Path = [], out: Path[] = []): Path[] {
  if (Array.isArray(v)) v.forEach((x, i) => leaves(x, [...at, i], out));
  else if (typeof v === 'object' && v !== null) for (const [k, x] of Object.entries(v)) leaves(x, [...at, k], out);
  else out.push(at);
  return out;
}

function setAt(root: unknown, path: Path, value: unknown): unknown {
  if (path.length === 0) return value;
  const copy = (Array.isArray(root) ? [...(root as unknown[])] : { ...(root as object) }) as Record<string | number, unknown>;
  copy[path[0]!] = setAt((root as Record<string | number, unknown>)[path[0]!], path.slice(1), value);
  return copy;
}

const presetJson = (name: string): unknown => JSON.parse(JSON.stringify(getPreset(name)!));

/** A preset with 1–4 leaves replaced by nasty numbers or any JSON. */
const mutatedScene = fc
  .tuple(fc.constantFrom('seed-floor', 'office', 'maze'), fc.array(fc.tuple(fc.nat(), fc.oneof(nasty, anyJson)), { minLength: 1, maxLength: 4 }))
  .map(([name, edits]) => {
    let v = presetJson(name);
    const paths = leaves(v);
    for (const [k, x] of edits) v = setAt(v, paths[k % paths.length]!, x);
    return v;
  });

/** A small scene of random walls, start and goal, with nasty numbers anywhere. */
const randomScene = fc.record(
  {
    walls: fc.array(fc.tuple(nasty, nasty, nasty, nasty), { maxLength: 12 }),
    start: fc.record({ x: nasty, y: nasty, theta: nasty }),
    goal: fc.record({ x: nasty, y: nasty }),
    lidar: fc.record({ beams: nasty, rateHz: nasty, rangeMax: nasty }, { requiredKeys: [] }),
    robot: fc.record({ bodyRadius: nasty, maxWheelSpeed: nasty }, { requiredKeys: [] }),
    name: fc.string({ maxLength: 300 }),
  },
  { requiredKeys: ['walls', 'start', 'goal'] },
);

/** Scenes that are mostly acceptable: walls anywhere up to ±600 m (some span more than the limit), a few to 40 of them. */
const coord = fc.oneof(
  { weight: 4, arbitrary: fc.double({ min: -30, max: 30, noNaN: true }) },
  { weight: 1, arbitrary: fc.double({ min: -600, max: 600, noNaN: true }) },
  { weight: 2, arbitrary: fc.integer({ min: -20, max: 20 }) },
);
const wildScene = fc.record({
  walls: fc.array(fc.tuple(coord, coord, coord, coord), { minLength: 1, maxLength: 40 }),
  start: fc.record({ x: coord, y: coord, theta: fc.double({ min: -10, max: 10, noNaN: true }) }),
  goal: fc.record({ x: coord, y: coord }),
});

/** Whatever parseScene accepted must be inside every limit. */
function withinLimits(s: Scene): void {
  const xs = [s.start.x, s.goal.x, ...s.walls.flatMap((w) => [w[0], w[2]])];
  const ys = [s.start.y, s.goal.y, ...s.walls.flatMap((w) => [w[1], w[3]])];
  for (const v of [...xs, ...ys]) expect(Math.abs(v)).toBeLessThanOrEqual(MAX_COORDINATE_M);
  expect(Math.max(...xs) - Math.min(...xs)).toBeLessThanOrEqual(MAX_SCENE_EXTENT_M);
  expect(Math.max(...ys) - Math.min(...ys)).toBeLessThanOrEqual(MAX_SCENE_EXTENT_M);
  expect(s.walls.length).toBeLessThanOrEqual(MAX_WALLS);
  expect(s.lidar.beams).toBeLessThanOrEqual(LIDAR_BEAMS.max);
  expect(s.lidar.rateHz).toBeGreaterThanOrEqual(LIDAR_RATE_HZ.min);
  expect(s.lidar.rateHz).toBeLessThanOrEqual(LIDAR_RATE_HZ.max);
}

function check(input: unknown): Scene | null {
  const r = parseScene(input);
  if (!r.ok) {
    expect(r.errors.length).toBeGreaterThan(0);
    for (const e of r.errors) expect(isOneLine(formatSceneError(e)), formatSceneError(e)).toBe(true);
    return null;
  }
  withinLimits(r.scene);
  return r.scene;
}

describe('fuzz: scenes', () => {
  it('any JSON value or text: parseScene answers with a scene or one-line errors, never a throw', () => {
    fc.assert(fc.property(fc.oneof(anyJson, fc.string({ maxLength: 200 })), (v) => void check(v)), budget(400));
    // Text shapes that break naive parsers: deep nesting, a number too large for a double.
    expect(check('['.repeat(100_000))).toBeNull();
    expect(check('{"walls":[[0,0,1e400,0]],"start":{"x":0,"y":0},"goal":{"x":1,"y":1}}')).toBeNull();
  });

  it('mutated presets and random scenes: accepted ones are within every limit, the rest say why', () => {
    fc.assert(fc.property(fc.oneof(mutatedScene, randomScene), (v) => void check(v)), budget(300));
  });

  it('an accepted scene indexes in cells bounded by its walls, and its reference path is bounded work', () => {
    let accepted = 0;
    fc.assert(
      fc.property(wildScene, (v) => {
        const s = check(v);
        if (!s) return;
        accepted++;
        const w = new World(s.walls);
        expect(w.cols * w.rows).toBeLessThanOrEqual(Math.max(1024 + 4 * (w.cols + w.rows), CELLS_PER_WALL * s.walls.length + 4 * (w.cols + w.rows)));
        const r = shortestPath(s);
        const cells = r.costMap.grid.width * r.costMap.grid.height;
        expect(cells).toBeLessThanOrEqual(MAX_SHORTEST_CELLS * 1.2);
      }),
      budget(40),
    );
    expect(accepted, 'some random scenes must be accepted for this to test anything').toBeGreaterThan(0);
  });
});
