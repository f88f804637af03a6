import { describe, expect, it } from 'vitest';
import { getScenario, isScenarioName, SCENARIO_NAMES } from '../../src/scene/scenarios.js';
import { shortestPath } from '../../src/pilot/shortest.js';
import { World } from '../../src/sim/world.js';
import { isReachable } from '../../src/sim/reachable.js';
import { parseScene, serializeScene } from '../../src/io/scene/parse.js';

describe('generated scenarios', () => {
  it('are what they claim: reachable ones have a shortest path and the enclosed goal has none', () => {
    for (const n of SCENARIO_NAMES) {
      const s = getScenario(n);
      const sp = shortestPath(s.scene);
      expect(sp.ok, n).toBe(s.reachable);
      // Cross-check with the simulator's own configuration-space flood fill.
      expect(isReachable(new World(s.scene.walls), s.scene.start, s.scene.goal, s.scene.robot.bodyRadius), n).toBe(s.reachable);
    }
  });
});

describe('scenario scenes are valid rumbo-scene files', () => {
  it('round-trip through the scene serializer and parser', () => {
    for (const n of SCENARIO_NAMES) {
      expect(isScenarioName(n)).toBe(true);
      const s = getScenario(n).scene;
      const back = parseScene(serializeScene(s));
      expect(back.ok, n).toBe(true);
      if (back.ok) expect(back.scene.walls).toEqual(s.walls);
    }
    expect(isScenarioName('seed-floor')).toBe(false);
  });
});
