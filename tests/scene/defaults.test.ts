import { describe, expect, it } from 'vitest';
import { DEFAULT_LIDAR_NOISE, DEFAULT_ROBOT } from '../../src/core/params.js';
import { parseScene, serializeScene } from '../../src/io/scene/parse.js';
import { makeScene } from '../../src/scene/defaults.js';
import { generateRoomGrid } from '../../src/scene/generate.js';
import { getPreset, PRESET_NAMES } from '../../src/scene/presets.js';
import { getScenario, SCENARIO_NAMES } from '../../src/scene/scenarios.js';
import { box } from '../../src/scene/walls.js';

const spec = () => ({ walls: box(0, 0, 4, 3), start: { x: 1, y: 1, theta: 0.5 }, goal: { x: 3, y: 2 } });

describe('makeScene', () => {
  it('fills the same defaults as the scene file parser', () => {
    const r = parseScene(spec());
    expect(r.ok).toBe(true);
    if (r.ok) expect(makeScene(spec())).toEqual(r.scene);
    const partial = { ...spec(), name: 'x', seed: 9, robot: { bodyRadius: 0.1 }, noise: { lidar: { model: 'seed' as const } }, rooms: [{ name: 'a', x: 2, y: 2 }] };
    const p = parseScene(partial);
    expect(p.ok).toBe(true);
    if (p.ok) expect(makeScene(partial)).toEqual(p.scene);
    expect(makeScene(partial).robot).toEqual({ ...DEFAULT_ROBOT, bodyRadius: 0.1 });
    expect(makeScene(partial).noise.lidar).toEqual({ ...DEFAULT_LIDAR_NOISE, model: 'seed' });
  });

  it('shares nothing with its input or the defaults', () => {
    const input = spec();
    const s = makeScene(input);
    s.walls[0]![0] = 99;
    s.robot.bodyRadius = 1;
    s.noise.lidar.dropout = 0.5;
    s.start.x = 7;
    expect(input.walls[0]![0]).toBe(0);
    expect(input.start.x).toBe(1);
    expect(DEFAULT_ROBOT.bodyRadius).toBe(0.15);
    expect(makeScene(spec()).noise.lidar).toEqual(DEFAULT_LIDAR_NOISE);
  });
});

describe('scenes written in code', () => {
  it('are valid scene files: the parser reads back exactly what the builders made', () => {
    const scenes = [
      ...PRESET_NAMES.map((n) => getPreset(n)!),
      ...SCENARIO_NAMES.map((n) => getScenario(n).scene),
      generateRoomGrid({ seed: 5, walls: 300 }),
    ];
    for (const s of scenes) expect(parseScene(serializeScene(s)), s.name).toEqual({ ok: true, scene: s });
  });
});
