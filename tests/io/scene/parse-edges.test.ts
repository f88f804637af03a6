import { afterEach, describe, expect, it, vi } from 'vitest';
import { parseScene, serializeScene } from '../../../src/io/scene/parse.js';
import { formatSceneError } from '../../../src/io/scene/errors.js';
import { MAX_COORDINATE_M, MAX_NAME_CHARS, MAX_ROOMS, MAX_SCENE_FILE_BYTES, MAX_WALLS } from '../../../src/core/limits.js';
import type { Scene } from '../../../src/scene/types.js';

const box = (): number[][] => [
  [0, 0, 4, 0],
  [4, 0, 4, 4],
  [4, 4, 0, 4],
  [0, 4, 0, 0],
];
const base = (): Record<string, unknown> => ({ name: 'box', walls: box(), start: { x: 1, y: 1, theta: 0 }, goal: { x: 3, y: 3 } });
const withField = (patch: Record<string, unknown>): Record<string, unknown> => ({ ...base(), ...patch });
/** The error lines of a scene; [] when it is accepted. */
const errors = (v: unknown, options?: { clearance?: boolean }): string[] => {
  const r = parseScene(v, options);
  return r.ok ? [] : r.errors.map(formatSceneError);
};
const accepted = (v: unknown): Scene => {
  const r = parseScene(v);
  if (!r.ok) throw new Error(`expected the scene to be accepted: ${r.errors.map(formatSceneError).join('; ')}`);
  return r.scene;
};
/** The error of a start at (2, 0.1), inside the box's bottom wall (wall 0), when clearance is checked. */
const START_IN_WALL_0 = "start: inside wall 0 (the robot's 0.15 m radius overlaps it)";

describe('scene size limits: exactly at the limit accepted, one past refused', () => {
  it(`walls: ${MAX_WALLS} accepted, ${MAX_WALLS + 1} refused`, () => {
    const walls = Array.from({ length: MAX_WALLS }, (_, i) => [i * 0.02, 10, i * 0.02, 11]);
    expect(accepted({ walls, start: { x: 1, y: 1 }, goal: { x: 2, y: 2 } }).walls).toHaveLength(MAX_WALLS);
    expect(errors({ walls: [...walls, [0, 20, 1, 20]], start: { x: 1, y: 1 }, goal: { x: 2, y: 2 } })).toEqual([`walls: ${MAX_WALLS + 1} walls, more than rumbo takes (${MAX_WALLS})`]);
  });

  it(`rooms: ${MAX_ROOMS} accepted, ${MAX_ROOMS + 1} refused`, () => {
    const rooms = Array.from({ length: MAX_ROOMS }, (_, i) => ({ name: `r${i}`, x: 2, y: 2 }));
    expect(accepted(withField({ rooms })).rooms).toHaveLength(MAX_ROOMS);
    expect(errors(withField({ rooms: [...rooms, { name: 'one more', x: 2, y: 2 }] }))).toEqual([`rooms: ${MAX_ROOMS + 1} rooms, more than rumbo takes (${MAX_ROOMS})`]);
  });

  it(`names of the scene and of a room: ${MAX_NAME_CHARS} characters kept, ${MAX_NAME_CHARS + 1} refused`, () => {
    const long = 'n'.repeat(MAX_NAME_CHARS);
    const s = accepted(withField({ name: long, rooms: [{ name: long, x: 2, y: 2 }] }));
    expect(s.name).toBe(long);
    expect(s.rooms).toEqual([{ name: long, x: 2, y: 2 }]);
    expect(errors(withField({ name: `${long}x` }))).toEqual([`name: ${MAX_NAME_CHARS + 1} characters, more than ${MAX_NAME_CHARS}`]);
    expect(errors(withField({ rooms: [{ name: 'ok', x: 2, y: 2 }, { name: `${long}x`, x: 2, y: 2 }] }))).toEqual([`rooms[1].name: ${MAX_NAME_CHARS + 1} characters, more than ${MAX_NAME_CHARS}`]);
  });

  it(`coordinates: ±${MAX_COORDINATE_M} m accepted, a little farther refused with its path`, () => {
    // Rooms are not part of the scene's extent: only the coordinate limit applies to them.
    const s = accepted(withField({ rooms: [{ name: 'far', x: MAX_COORDINATE_M, y: -MAX_COORDINATE_M }] }));
    expect(s.rooms).toEqual([{ name: 'far', x: MAX_COORDINATE_M, y: -MAX_COORDINATE_M }]);
    const past = MAX_COORDINATE_M + 0.5;
    expect(errors(withField({ rooms: [{ name: 'far', x: past, y: 0 }] }))).toEqual([`rooms[0].x: ${past} m is farther from the origin than rumbo takes (±${MAX_COORDINATE_M} m)`]);
    expect(errors(withField({ rooms: [{ name: 'far', x: 0, y: -past }] }))).toEqual([`rooms[0].y: ${-past} m is farther from the origin than rumbo takes (±${MAX_COORDINATE_M} m)`]);
  });

  it(`scene text: ${MAX_SCENE_FILE_BYTES} characters parsed, one more refused before parsing`, () => {
    const json = JSON.stringify(base());
    const atLimit = json + ' '.repeat(MAX_SCENE_FILE_BYTES - json.length);
    expect(atLimit).toHaveLength(MAX_SCENE_FILE_BYTES);
    expect(accepted(atLimit).name).toBe('box');
    expect(errors(`${atLimit} `)).toEqual([`${MAX_SCENE_FILE_BYTES + 1} characters, more than a scene may have (${MAX_SCENE_FILE_BYTES})`]);
  });
});

describe('the scene extent (the box of walls, start and goal)', () => {
  it('1000 m × 1000 m is accepted; 1 m more either way is refused', () => {
    const walls = [
      [0, 0, 1000, 0],
      [0, 1000, 1000, 1000],
    ];
    expect(accepted({ walls, start: { x: 1, y: 1 }, goal: { x: 999, y: 999 } }).walls).toEqual(walls);
    expect(errors({ walls: [[0, 0, 1001, 0]], start: { x: 1, y: 1 }, goal: { x: 2, y: 13.5 } })).toEqual([
      'the walls, start and goal span 1001 m × 13.5 m; rumbo takes scenes up to 1000 m on a side',
    ]);
    expect(errors({ walls: [[0, 0, 0, 1001]], start: { x: 1, y: 1 }, goal: { x: 12.5, y: 2 } })).toEqual([
      'the walls, start and goal span 12.5 m × 1001 m; rumbo takes scenes up to 1000 m on a side',
    ]);
  });

  it('writes spans of 100 m and more without decimals, shorter ones with one', () => {
    expect(errors({ walls: [[0, 0, 1001, 0]], start: { x: 1, y: 1 }, goal: { x: 2, y: 100 } })).toEqual([
      'the walls, start and goal span 1001 m × 100 m; rumbo takes scenes up to 1000 m on a side',
    ]);
    expect(errors({ walls: [[0, 0, 1001, 0]], start: { x: 1, y: 1 }, goal: { x: 2, y: 99.5 } })).toEqual([
      'the walls, start and goal span 1001 m × 99.5 m; rumbo takes scenes up to 1000 m on a side',
    ]);
  });

  it('counts a start and a goal that lie beyond every wall, on either side', () => {
    // The walls alone span 1 m; the start and the goal stretch the box to 1100 m × 1100 m.
    const far = { walls: [[0, 0, 1, 0]], start: { x: -500, y: -500 }, goal: { x: 600, y: 600 } };
    const msg = 'the walls, start and goal span 1100 m × 1100 m; rumbo takes scenes up to 1000 m on a side';
    expect(errors(far)).toEqual([msg]);
    expect(errors({ ...far, start: { x: 600, y: 600 }, goal: { x: -500, y: -500 } })).toEqual([msg]);
  });

  it('a scene that does not fit is not also checked for clearance', () => {
    // The start overlaps the long wall, but the extent error is the one to fix first.
    expect(errors({ walls: [[0, 0, 1001, 0]], start: { x: 2, y: 0.1 }, goal: { x: 2, y: 5 } })).toEqual([
      'the walls, start and goal span 1001 m × 5.0 m; rumbo takes scenes up to 1000 m on a side',
    ]);
  });
});

describe('geometry checks only run on sound walls and a sound robot', () => {
  const farApart = { start: { x: -600, y: 0 }, goal: { x: 600, y: 0 } };
  it('missing, non-array or too many walls: that one error, no extent check on what is left', () => {
    expect(errors({ ...farApart })).toEqual(['walls: missing']);
    expect(errors({ ...farApart, walls: 'none' })).toEqual(['walls: expected an array of [x1, y1, x2, y2]']);
    const many = Array.from({ length: MAX_WALLS + 1 }, () => [0, 10, 0, 11]);
    expect(errors({ ...farApart, walls: many })).toEqual([`walls: ${MAX_WALLS + 1} walls, more than rumbo takes (${MAX_WALLS})`]);
  });

  it('a broken wall stops the clearance check (the remaining walls would be misnumbered)', () => {
    // Without walls[0], the box's bottom wall would be reported as "wall 0", wrongly.
    const inBottom = (first: unknown): string[] => errors({ walls: [first, ...box()], start: { x: 2, y: 0.1 }, goal: { x: 2, y: 2 } });
    expect(inBottom('x')).toEqual(['walls[0]: expected [x1, y1, x2, y2]']);
    expect(inBottom([0, 0, 1])).toEqual(['walls[0]: expected [x1, y1, x2, y2], got 3 numbers']);
    expect(inBottom([0, 0, 'x', 1])).toEqual(['walls[0][2]: expected a number']);
    expect(inBottom([1, 1, 1, 1])).toEqual(['walls[0]: zero-length wall (both ends are the same point)']);
    // The same start with sound walls is refused for clearance, so it is the broken wall that stopped it.
    expect(errors({ walls: box(), start: { x: 2, y: 0.1 }, goal: { x: 2, y: 2 } })).toEqual([START_IN_WALL_0]);
  });

  it('a wall of four non-numbers is reported once per coordinate, not also as zero-length', () => {
    expect(errors(withField({ walls: [[null, 'a', true, {}]] }))).toEqual([0, 1, 2, 3].map((k) => `walls[0][${k}]: expected a number`));
  });

  it('an invalid robot stops the clearance check (its radius is unknown)', () => {
    const inWall = { walls: box(), start: { x: 2, y: 0.1 }, goal: { x: 2, y: 2 } };
    expect(errors({ ...inWall, robot: { bodyRadius: 50 } })).toEqual(['robot.bodyRadius: must be a number in 0.02..5, got 50']);
    expect(errors({ ...inWall, robot: { wheelBase: 0 } })).toEqual(['robot.wheelBase: must be a number in 0.02..10, got 0']);
  });

  it('clearance: false accepts a start and a goal inside walls; the default refuses them', () => {
    const inWall = { walls: box(), start: { x: 2, y: 0.1 }, goal: { x: 3.95, y: 2 } };
    expect(errors(inWall, { clearance: false })).toEqual([]);
    expect(errors(inWall, { clearance: true })).toEqual([START_IN_WALL_0, "goal: inside wall 1 (closer than the robot's 0.15 m radius, unreachable)"]);
    expect(errors(inWall)).toHaveLength(2);
    // Other errors still count with clearance off.
    expect(errors({ ...inWall, seed: -1 }, { clearance: false })).toEqual(['seed: must be an integer in 0..4294967295']);
  });
});

describe('field ranges at their edges', () => {
  it.each([
    ['seed 0', { seed: 0 }],
    ['seed 4294967295', { seed: 0xffffffff }],
    ['lidar rangeMin 0', { lidar: { rangeMin: 0, rangeMax: 0.1 } }],
    ['lidar rangeMin just under 100 m, rangeMax 100 m', { lidar: { rangeMin: 99.9, rangeMax: 100 } }],
    ['dropout 0 and maxRangeProb 1', { noise: { lidar: { dropout: 0, maxRangeProb: 1 } } }],
    ['dropout 1 and maxRangeProb 0', { noise: { lidar: { dropout: 1, maxRangeProb: 0 } } }],
    ['lidar noise magnitudes of 0', { noise: { lidar: { f: 0, sigmaMin: 0 } } }],
    ['odometry noise of 0', { noise: { odometry: { f: 0, alpha1: 0, radiusBias: 0, baseBias: 0, slipRate: 0 } } }],
    ['biases just inside ±0.5', { noise: { odometry: { radiusBias: 0.499, baseBias: -0.499 } } }],
    ['biases just inside ∓0.5', { noise: { odometry: { radiusBias: -0.499, baseBias: 0.499 } } }],
    ['a slip rate of 100 per metre', { noise: { odometry: { slipRate: 100 } } }],
    ['an odometry noise of 1', { noise: { odometry: { alpha2: 1 } } }],
  ])('accepts %s and keeps it', (_what, patch) => {
    const s = accepted(withField(patch));
    const p = patch as { seed?: number; lidar?: object; noise?: { lidar?: object; odometry?: object } };
    if (p.seed !== undefined) expect(s.seed).toBe(p.seed);
    if (p.lidar) expect(s.lidar).toMatchObject(p.lidar);
    if (p.noise?.lidar) expect(s.noise.lidar).toMatchObject(p.noise.lidar);
    if (p.noise?.odometry) expect(s.noise.odometry).toMatchObject(p.noise.odometry);
  });

  it.each([
    ['seed 4294967296', { seed: 2 ** 32 }, 'seed: must be an integer in 0..4294967295'],
    ['seed -1', { seed: -1 }, 'seed: must be an integer in 0..4294967295'],
    ['rangeMin 100 m', { lidar: { rangeMin: 100, rangeMax: 100 } }, 'lidar.rangeMin: must be a number in 0..100 m, got 100'],
    ['rangeMin below 0', { lidar: { rangeMin: -0.01 } }, 'lidar.rangeMin: must be a number in 0..100 m, got -0.01'],
    ['rangeMax equal to rangeMin', { lidar: { rangeMin: 2, rangeMax: 2 } }, 'lidar.rangeMax: must be greater than rangeMin (2 m)'],
    // The bad rangeMax is not compared with rangeMin: the default it falls back to (6 m) is not the user's.
    ['a rangeMax out of range', { lidar: { rangeMin: 10, rangeMax: 200 } }, 'lidar.rangeMax: must be a number in 0.1..100 m, got 200'],
    ['dropout below 0', { noise: { lidar: { dropout: -0.01 } } }, 'noise.lidar.dropout: must be a probability in [0, 1]'],
    ['maxRangeProb above 1', { noise: { lidar: { maxRangeProb: 1.01 } } }, 'noise.lidar.maxRangeProb: must be a probability in [0, 1]'],
    ['maxRangeProb below 0', { noise: { lidar: { maxRangeProb: -0.5 } } }, 'noise.lidar.maxRangeProb: must be a probability in [0, 1]'],
    ['a lidar noise above 1', { noise: { lidar: { sigmaRel: 1.5 } } }, 'noise.lidar.sigmaRel: must be a number in 0..1, got 1.5'],
    ['radiusBias 0.5', { noise: { odometry: { radiusBias: 0.5 } } }, 'noise.odometry.radiusBias: must be a relative error in (−0.5, 0.5)'],
    ['radiusBias -0.5', { noise: { odometry: { radiusBias: -0.5 } } }, 'noise.odometry.radiusBias: must be a relative error in (−0.5, 0.5)'],
    ['baseBias 0.5', { noise: { odometry: { baseBias: 0.5 } } }, 'noise.odometry.baseBias: must be a relative error in (−0.5, 0.5)'],
    ['baseBias -0.5', { noise: { odometry: { baseBias: -0.5 } } }, 'noise.odometry.baseBias: must be a relative error in (−0.5, 0.5)'],
    ['a negative slip rate', { noise: { odometry: { slipRate: -0.1 } } }, 'noise.odometry.slipRate: must not be negative'],
    ['a slip rate above 100 per metre', { noise: { odometry: { slipRate: 100.5 } } }, 'noise.odometry.slipRate: must be a number in 0..100 per metre, got 100.5'],
    // Only the slip rate goes up to 100: the other odometry noises stop at 1.
    ['an odometry noise above 1', { noise: { odometry: { alpha3: 2 } } }, 'noise.odometry.alpha3: must be a number in 0..1, got 2'],
    ['a negative odometry noise', { noise: { odometry: { f: -1 } } }, 'noise.odometry.f: must not be negative'],
  ])('refuses %s, and says only that', (_what, patch, message) => {
    expect(errors(withField(patch))).toEqual([message]);
  });
});

describe('input that is not a scene object', () => {
  it.each([
    ['null', 'null'],
    ['a number', '5'],
    ['a string', '"box"'],
  ])('refuses %s as JSON text', (_what, text) => {
    expect(errors(text)).toEqual(['expected a JSON object (a rumbo-scene)']);
  });

  it('refuses a null start or goal with the shape it expected', () => {
    expect(errors(withField({ start: null, goal: null }))).toEqual(['start: expected { "x": m, "y": m, "theta": rad }', 'goal: expected { "x": m, "y": m }']);
    expect(errors(withField({ robot: null }))).toEqual(['robot: expected an object']);
  });
});

describe('JSON syntax errors', () => {
  afterEach(() => vi.restoreAllMocks());

  it('say line and column and what, without the engine\'s "in JSON at position"', () => {
    expect(errors('{"a":1,}')).toEqual(['JSON syntax error at line 1, column 8: Expected double-quoted property name']);
    expect(errors('{\n  "name": "box",\n  "seed": 1,\n}\n')).toEqual(['JSON syntax error at line 4, column 1: Expected double-quoted property name']);
    expect(errors('[1 2]')).toEqual(["JSON syntax error at line 1, column 4: Expected ',' or ']' after array element"]);
  });

  it('place a raw line break inside a string on the line it breaks', () => {
    expect(errors('{"name": "ab\ncd"}')).toEqual(['JSON syntax error at line 1, column 13: Bad control character in string literal']);
  });

  it('reads the place from the form Firefox writes ("JSON.parse: … at line L column C of the JSON data")', () => {
    vi.spyOn(JSON, 'parse').mockImplementation(() => {
      throw new SyntaxError("JSON.parse: expected property name or '}' at line 2 column 3 of the JSON data");
    });
    expect(errors('{\n ,}')).toEqual(["JSON syntax error at line 2, column 3: expected property name or '}'"]);
  });

  it('takes Firefox\'s line and column of more than one digit', () => {
    vi.spyOn(JSON, 'parse').mockImplementation(() => {
      throw new SyntaxError('JSON.parse: unexpected character at line 12 column 34 of the JSON data');
    });
    expect(errors('{}')).toEqual(['JSON syntax error at line 12, column 34: unexpected character']);
  });

  it('a parser that runs out of stack is a nesting error, not a crash', () => {
    vi.spyOn(JSON, 'parse').mockImplementation(() => {
      throw new RangeError('Maximum call stack size exceeded');
    });
    expect(errors('[[[[]]]]')).toEqual(['JSON nested too deeply to be a scene']);
  });
});

describe('serializeScene text', () => {
  it('writes the walls after the name, one a line, and ends with a single newline', () => {
    const s = accepted(base());
    const text = serializeScene(s);
    expect(text).toContain('  "name": "box",\n  "walls": [\n    [0, 0, 4, 0],\n    [4, 0, 4, 4],\n    [4, 4, 0, 4],\n    [0, 4, 0, 0]\n  ],\n  "start": {');
    expect(text.endsWith('}\n')).toBe(true);
    expect(text.endsWith('\n\n')).toBe(false);
    expect(accepted(text)).toEqual(s);
  });
});
