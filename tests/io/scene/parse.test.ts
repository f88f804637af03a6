import { describe, expect, it } from 'vitest';
import { parseScene, serializeScene } from '../../../src/io/scene/parse.js';
import { DEFAULT_SCENE_SEED } from '../../../src/scene/defaults.js';
import { formatSceneError, type SceneResult } from '../../../src/io/scene/errors.js';
import { DEFAULT_LIDAR, DEFAULT_NOISE, DEFAULT_ROBOT } from '../../../src/core/params.js';

const base = () => ({
  format: 'rumbo-scene',
  version: 1,
  name: 'box',
  walls: [
    [0, 0, 4, 0],
    [4, 0, 4, 4],
    [4, 4, 0, 4],
    [0, 4, 0, 0],
  ],
  start: { x: 1, y: 1, theta: 0.5 },
  goal: { x: 3, y: 3 },
});

/** The error lines of a scene that must fail. */
function errorsOf(v: unknown): string[] {
  const r: SceneResult = parseScene(v);
  if (r.ok) throw new Error('expected the scene to be rejected');
  return r.errors.map(formatSceneError);
}

function withField(patch: Record<string, unknown>): unknown {
  return { ...base(), ...patch };
}

describe('parseScene', () => {
  it('accepts a minimal scene and fills every default', () => {
    const r = parseScene({ walls: [[0, 0, 1, 0]], start: { x: 0, y: 1 }, goal: { x: 2, y: 2 } });
    expect(r.ok).toBe(true);
    if (!r.ok) return;
    expect(r.scene.format).toBe('rumbo-scene');
    expect(r.scene.version).toBe(1);
    expect(r.scene.start).toEqual({ x: 0, y: 1, theta: 0 });
    expect(r.scene.robot).toEqual(DEFAULT_ROBOT);
    expect(r.scene.lidar).toEqual(DEFAULT_LIDAR);
    expect(r.scene.noise).toEqual(DEFAULT_NOISE);
    expect(r.scene.seed).toBe(DEFAULT_SCENE_SEED);
  });

  it('merges partial robot, lidar and noise blocks over the defaults', () => {
    const r = parseScene(withField({ robot: { bodyRadius: 0.1 }, lidar: { beams: 180 }, noise: { lidar: { model: 'seed', f: 0.02 } }, seed: 7 }));
    if (!r.ok) throw new Error(JSON.stringify(r.errors));
    expect(r.scene.robot).toEqual({ ...DEFAULT_ROBOT, bodyRadius: 0.1 });
    expect(r.scene.lidar.beams).toBe(180);
    expect(r.scene.noise.lidar).toEqual({ ...DEFAULT_NOISE.lidar, model: 'seed', f: 0.02 });
    expect(r.scene.noise.odometry).toEqual(DEFAULT_NOISE.odometry);
    expect(r.scene.seed).toBe(7);
  });

  it('round-trips through serializeScene, as text that parses the same', () => {
    const r = parseScene(withField({ rooms: [{ name: '1', x: 2, y: 2 }], robot: { maxWheelSpeed: 0.25 } }));
    if (!r.ok) throw new Error('bad');
    const text = serializeScene(r.scene);
    expect(text.split('\n').filter((l) => /^\s+\[[-\d.]+, /.test(l)).length).toBe(4); // one wall a line
    const back = parseScene(text);
    expect(back).toEqual(r);
  });

  it('reports JSON syntax errors with line and column', () => {
    const text = '{\n  "walls": [],\n  "start": { "x": 1, },\n}';
    const errs = errorsOf(text);
    expect(errs).toHaveLength(1);
    expect(errs[0]).toMatch(/^JSON syntax error at line 3, column 22: /);
    expect(errorsOf('{ "walls": [')[0]).toMatch(/^JSON syntax error at line 1, column 13/);
  });

  it.each([
    ['not an object', [1, 2], 'expected a JSON object (a rumbo-scene)'],
    ['wrong format', { format: 'svg' }, 'format: expected "rumbo-scene", got "svg"'],
    ['future version', { version: 99 }, 'version 99 is not supported (this rumbo reads version 1)'],
    ['version not a number', { version: '1' }, 'version: expected a number'],
    ['name not a string', { name: 3 }, 'name: expected a string'],
    ['unknown top-level field', { robto: {} }, 'robto: unknown field'],
    ['walls missing', { walls: undefined }, 'walls: missing'],
    ['walls not an array', { walls: {} }, 'walls: expected an array of [x1, y1, x2, y2]'],
    ['wall of 3 numbers', { walls: [[0, 0, 1]] }, 'walls[0]: expected [x1, y1, x2, y2], got 3 numbers'],
    ['wall not an array', { walls: [[0, 0, 1, 0], 'x'] }, 'walls[1]: expected [x1, y1, x2, y2]'],
    ['wall coordinate not a number', { walls: [[0, 0, 1, 0], [0, 0, 1, 0], [0, 0, 1, 0], [0, 1, 'a', 2]] }, 'walls[3][2]: expected a number'],
    ['wall coordinate null', { walls: [[0, 0, null, 1]] }, 'walls[0][2]: expected a number'],
    ['zero-length wall', { walls: [[1, 1, 1, 1]] }, 'walls[0]: zero-length wall (both ends are the same point)'],
    ['start missing', { start: undefined }, 'start: missing'],
    ['goal missing', { goal: undefined }, 'goal: missing'],
    ['start not an object', { start: [1, 2] }, 'start: expected { "x": m, "y": m, "theta": rad }'],
    ['start.x not a number', { start: { x: '1', y: 1 } }, 'start.x: expected a number'],
    ['start.theta not a number', { start: { x: 1, y: 1, theta: null } }, 'start.theta: expected a number'],
    ['goal.y missing', { goal: { x: 1 } }, 'goal.y: missing'],
    ['goal with theta', { goal: { x: 1, y: 1, theta: 0 } }, 'goal.theta: unknown field'],
    ['start inside a wall', { start: { x: 0.1, y: 2 } }, "start: inside wall 3 (the robot's 0.15 m radius overlaps it)"],
    ['goal inside a wall', { goal: { x: 3.95, y: 2 } }, "goal: inside wall 1 (closer than the robot's 0.15 m radius, unreachable)"],
    ['robot not an object', { robot: 5 }, 'robot: expected an object'],
    ['unknown robot field', { robot: { wheelRadiu: 0.03 } }, 'robot.wheelRadiu: unknown field (expected one of wheelRadius, wheelBase, bodyRadius, maxWheelSpeed, maxWheelAccel, stepsPerRev, microsteps)'],
    ['negative wheel radius', { robot: { wheelRadius: -1 } }, 'robot.wheelRadius: must be a number in 0.005..1, got -1'],
    ['fractional microsteps', { robot: { microsteps: 2.5 } }, 'robot.microsteps: must be an integer in 1..256, got 2.5'],
    ['robot field not a number', { robot: { wheelBase: 'wide' } }, 'robot.wheelBase: expected a number'],
    ['zero beams', { lidar: { beams: 0 } }, 'lidar.beams: must be an integer in 1..20000, got 0'],
    ['zero rate', { lidar: { rateHz: 0 } }, 'lidar.rateHz: must be a number in 1..50 Hz, got 0'],
    ['negative rangeMin', { lidar: { rangeMin: -1 } }, 'lidar.rangeMin: must be a number in 0..100 m, got -1'],
    ['rangeMax below rangeMin', { lidar: { rangeMin: 2, rangeMax: 1 } }, 'lidar.rangeMax: must be greater than rangeMin (2 m)'],
    ['noise not an object', { noise: 'loud' }, 'noise: expected an object { "lidar": {…}, "odometry": {…} }'],
    ['unknown noise block', { noise: { wheels: {} } }, 'noise.wheels: unknown field (expected lidar or odometry)'],
    ['unknown lidar noise model', { noise: { lidar: { model: 'perlin' } } }, "noise.lidar.model: unknown noise model 'perlin' (expected none, seed or realistic)"],
    ['unknown odometry noise model', { noise: { odometry: { model: 'gaussian' } } }, "noise.odometry.model: unknown noise model 'gaussian' (expected none, seed or motion)"],
    ['noise model not a string', { noise: { odometry: { model: 1 } } }, 'noise.odometry.model: expected a string'],
    ['dropout above 1', { noise: { lidar: { dropout: 1.5 } } }, 'noise.lidar.dropout: must be a probability in [0, 1]'],
    ['negative alpha', { noise: { odometry: { alpha1: -0.1 } } }, 'noise.odometry.alpha1: must not be negative'],
    ['absurd bias', { noise: { odometry: { baseBias: 0.9 } } }, 'noise.odometry.baseBias: must be a relative error in (−0.5, 0.5)'],
    ['fractional seed', { seed: 1.5 }, 'seed: must be an integer in 0..4294967295'],
    ['seed not a number', { seed: 'abc' }, 'seed: expected a number'],
    ['rooms not an array', { rooms: {} }, 'rooms: expected an array of { "name", "x", "y" }'],
    ['room without a name', { rooms: [{ x: 1, y: 1 }] }, 'rooms[0].name: missing'],
    ['room with a bad coordinate', { rooms: [{ name: 'a', x: 1, y: 'b' }] }, 'rooms[0].y: expected a number'],
    ['room not an object', { rooms: [3] }, 'rooms[0]: expected { "name": string, "x": m, "y": m }'],
    ['room with an unknown field', { rooms: [{ name: 'a', x: 1, y: 1, area: 3 }] }, 'rooms[0].area: unknown field'],
    ['room name not a string', { rooms: [{ name: 1, x: 1, y: 1 }] }, 'rooms[0].name: expected a string'],
    ['goal not an object', { goal: 'there' }, 'goal: expected { "x": m, "y": m }'],
    ['unknown start field', { start: { x: 1, y: 1, heading: 0 } }, 'start.heading: unknown field'],
    ['negative rangeMax', { lidar: { rangeMax: -6 } }, 'lidar.rangeMax: must be a number in 0.1..100 m, got -6'],
    ['unknown lidar field', { lidar: { fov: 6.28 } }, 'lidar.fov: unknown field (expected one of beams, rateHz, rangeMin, rangeMax, mountYaw)'],
    ['lidar noise not an object', { noise: { lidar: 'seed' } }, 'noise.lidar: expected an object'],
    ['a wall beyond the coordinate limit', { walls: [[0, 0, 4, 0], [1e18, 0, 1e18, 1]] }, 'walls[1][0]: 1000000000000000000 m is farther from the origin than rumbo takes (±100000 m)'],
    ['a start at 1e308', { start: { x: 1e308, y: 1 } }, 'start.x: 1e+308 m is farther from the origin than rumbo takes (±100000 m)'],
    ['a scene wider than the extent limit', { walls: [[-1000, -1000, 1000, -1000], [1000, -1000, 1000, 1000]] }, 'the walls, start and goal span 2000 m × 2000 m; rumbo takes scenes up to 1000 m on a side'],
    ['a rate of 1e-300 Hz', { lidar: { rateHz: 1e-300 } }, 'lidar.rateHz: must be a number in 1..50 Hz, got 1e-300'],
    ['a rate of 1e300 Hz', { lidar: { rateHz: 1e300 } }, 'lidar.rateHz: must be a number in 1..50 Hz, got 1e+300'],
    ['a body the size of a house', { robot: { bodyRadius: 50 } }, 'robot.bodyRadius: must be a number in 0.02..5, got 50'],
    ['a range beyond any LDS', { lidar: { rangeMax: 1e9 } }, 'lidar.rangeMax: must be a number in 0.1..100 m, got 1000000000'],
    ['a noise σ of a kilometre', { noise: { lidar: { sigmaMin: 1000 } } }, 'noise.lidar.sigmaMin: must be a number in 0..1, got 1000'],
    ['a name longer than 200 characters', { name: 'x'.repeat(201) }, 'name: 201 characters, more than 200'],
    ['more walls than the limit', { walls: Array.from({ length: 50_001 }, (_, i) => [i, 10, i, 11]) }, 'walls: 50001 walls, more than rumbo takes (50000)'],
    ['more rooms than the limit', { rooms: Array.from({ length: 1001 }, () => ({ name: 'r', x: 0, y: 0 })) }, 'rooms: 1001 rooms, more than rumbo takes (1000)'],
    ['unknown odometry noise field', { noise: { odometry: { sigma: 1 } } }, 'noise.odometry.sigma: unknown field (expected one of model, f, alpha1, alpha2, alpha3, alpha4, radiusBias, baseBias, slipRate)'],
  ])('rejects %s', (_what, patch, message) => {
    const v = Array.isArray(patch) ? patch : withField(patch as Record<string, unknown>);
    expect(errorsOf(v)).toContain(message);
  });

  it('reports every problem, not only the first', () => {
    const errs = errorsOf(withField({ walls: [[0, 0, 'x', 1]], goal: undefined, seed: -1 }));
    expect(errs).toEqual(['walls[0][2]: expected a number', 'goal: missing', 'seed: must be an integer in 0..4294967295']);
  });

  it('checks the start against the robot radius it is given', () => {
    expect(parseScene(withField({ start: { x: 0.12, y: 2 }, robot: { bodyRadius: 0.1 } })).ok).toBe(true);
    expect(errorsOf(withField({ start: { x: 0.12, y: 2 } }))[0]).toMatch(/^start: inside wall 3/);
  });
});
