import { describe, expect, it } from 'vitest';
import { getPreset } from '../../src/scene/presets.js';
import { getScenario } from '../../src/scene/scenarios.js';
import { runMission } from '../../src/pilot/mission.js';
import type { Scene } from '../../src/scene/types.js';

/**
 * The point of SLAM in a mission: its trajectory is far closer to the truth than dead
 * reckoning. Scenes with loops and long legs, several seeds; each mission takes a second or
 * two. Measured (GridPlanner + GridSlam, eighteenth round): SLAM ATE 5–18 mm, 11–28 % of
 * odometry's.
 */
const CASES: [string, () => Scene, number][] = [
  ['seed-floor', () => getPreset('seed-floor')!, 3],
  ['seed-floor', () => getPreset('seed-floor')!, 7],
  ['office', () => getPreset('office')!, 2],
  ['maze-6x6', () => getScenario('maze-6x6').scene, 4],
  // Seed 1's odometry drifted only 1.50 cm (1.49 cm since the eighteenth round's SLAM): too
  // little to beat by a wide margin; seed 6's drifts 3.5 cm.
  ['rooms-doors', () => getScenario('rooms-doors').scene, 6],
];

describe('closed-loop missions: GridSlam beats odometry by a wide margin', () => {
  for (const [name, scene, seed] of CASES) {
    it(`${name}, seed ${seed}: reached, SLAM ATE under half of odometry's and under 5 cm`, async () => {
      const r = await runMission(scene(), { planner: 'grid', slam: 'grid', seed, maxSeconds: 240, skipShortest: true });
      expect(r.outcome).toBe('reached');
      expect(r.collisions).toBe(0);
      // Odometry drifts measurably on these runs, so the comparison means something.
      expect(r.odometryAteRmseM).toBeGreaterThan(0.015);
      expect(r.ateRmseM).toBeLessThan(0.5 * r.odometryAteRmseM);
      expect(r.ateRmseM).toBeLessThan(0.05);
    });
  }
});
