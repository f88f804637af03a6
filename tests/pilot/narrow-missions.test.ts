/**
 * Whole missions through narrow passages, as issue 11 reported them: a user's 6 × 6 m
 * serpentine whose 1.2 m corridors each narrow to a 0.6 m gap ended `unreachable` on the SLAM
 * map after two gaps. And the other side of the promise: a room whose only openings are
 * narrower than the robot is reported unreachable, in bounded simulated time, without a touch.
 */
import { describe, expect, it } from 'vitest';
import { runMission } from '../../src/pilot/mission.js';
import { makeScene } from '../../src/scene/defaults.js';
import { narrowScenario } from '../../src/scene/narrow.js';
import type { Wall } from '../../src/scene/types.js';
import { hWall, vWall } from '../../src/scene/walls.js';

/** The maze: five corridors of 1.2 m along x, joined at alternate ends, each crossed at x = 3 by a wall with a centred gap of `gap`. */
function serpentine(gap: number) {
  const walls: Wall[] = [...hWall(0, 0, 6), ...hWall(6, 0, 6), ...vWall(0, 0, 6), ...vWall(6, 0, 6)];
  for (let k = 1; k < 5; k++) walls.push(...(k % 2 === 1 ? hWall(k * 1.2, 0, 4.8) : hWall(k * 1.2, 1.2, 6)));
  for (let k = 0; k < 5; k++) {
    const c = k * 1.2 + 0.6;
    walls.push(...vWall(3, k * 1.2, (k + 1) * 1.2, [[c - gap / 2, c + gap / 2]]));
  }
  return makeScene({ name: `serpentine with ${gap} m gaps`, walls, start: { x: 0.6, y: 0.6, theta: 0 }, goal: { x: 0.6, y: 5.4 } });
}

describe('narrow passages, whole missions', () => {
  for (const slam of ['grid', 'seed'] as const) {
    it(`the issue's 6 × 6 m serpentine with 0.6 m gaps is reached on the ${slam} SLAM's map, untouched, near the shortest path`, async () => {
      const r = await runMission(serpentine(0.6), { planner: 'grid', slam, seed: 1, maxSeconds: 300 });
      expect(r.outcome, r.reason).toBe('reached');
      expect(r.collisions).toBe(0);
      expect(r.pathLengthM / r.shortestPathM!).toBeLessThan(1.2);
    }, 120_000);
  }

  it('the same serpentine with 0.32 m gaps (the robot is 0.30 m) is unreachable at the first gap, within seconds', async () => {
    const r = await runMission(serpentine(0.32), { planner: 'grid', slam: 'grid', seed: 2, maxSeconds: 300 });
    expect(r.outcome).toBe('unreachable');
    expect(r.reason).toMatch(/1 narrow place looked at from within 0\.8 m and found too narrow/);
    expect(r.collisions).toBe(0);
    expect(r.simSeconds).toBeLessThan(30);
  }, 120_000);

  for (const slam of ['grid', 'seed'] as const) {
    it(`a goal behind only 0.25 m gaps is reported unreachable on the ${slam} SLAM's map before a minute is up`, async () => {
      const { scene, reachable } = narrowScenario('narrow-closed:4')!;
      expect(reachable).toBe(false);
      const r = await runMission(scene, { planner: 'grid', slam, maxSeconds: 300 });
      expect(r.outcome).toBe('unreachable');
      expect(r.collisions).toBe(0);
      expect(r.simSeconds).toBeLessThan(60);
    }, 120_000);
  }
});
