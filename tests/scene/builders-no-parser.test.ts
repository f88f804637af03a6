import { describe, expect, it, vi } from 'vitest';

// Scenes written in code are complete without the file parser: if anything in src/scene
// reached for it, building them here would throw.
vi.mock('../../src/io/scene/parse.js', () => {
  const refuse = (): never => {
    throw new Error('the scene parser was called');
  };
  return { parseScene: refuse, parseJsonText: refuse, serializeScene: refuse };
});

const { getPreset, PRESET_NAMES } = await import('../../src/scene/presets.js');
const { getScenario, SCENARIO_NAMES } = await import('../../src/scene/scenarios.js');
const { generateRoomGrid } = await import('../../src/scene/generate.js');
const { DEFAULT_ROBOT, DEFAULT_LIDAR, DEFAULT_NOISE } = await import('../../src/core/params.js');
const parser = await import('../../src/io/scene/parse.js');

describe('scene builders', () => {
  it('build every preset, scenario and generated floor without the parser, defaults filled in', () => {
    expect(() => parser.parseScene('{}')).toThrow('the scene parser was called');
    const scenes = [
      ...PRESET_NAMES.map((n) => getPreset(n)!),
      ...SCENARIO_NAMES.map((n) => getScenario(n).scene),
      generateRoomGrid({ seed: 3, walls: 200 }),
    ];
    expect(scenes.length).toBe(PRESET_NAMES.length + SCENARIO_NAMES.length + 1);
    for (const s of scenes) {
      expect(s.format).toBe('rumbo-scene');
      expect(s.version).toBe(1);
      expect(s.robot).toEqual(DEFAULT_ROBOT);
      expect(s.lidar).toEqual(DEFAULT_LIDAR);
      expect(s.noise).toEqual(DEFAULT_NOISE);
      expect(s.walls.length).toBeGreaterThan(3);
    }
  });
});
