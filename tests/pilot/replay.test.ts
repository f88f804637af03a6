/**
 * "A scene plus a seed replays exactly" must hold on any machine: nothing that decides what the
 * robot does may read the wall clock, and nothing may depend on when someone else (a view, an
 * exporter) asked for the map. The missions below run through narrow passages, where the
 * planner replans on every scan and steers by the latest scan: the most decisions per second.
 */
import { describe, expect, it } from 'vitest';
import type { SlamEngine, SlamMap } from '../../src/core/contracts.js';
import { Rng } from '../../src/core/rng.js';
import { runMission, WALL_CLOCK_FIELDS, type MissionResult } from '../../src/pilot/mission.js';
import { narrowScenario } from '../../src/scene/narrow.js';
import { createSlam, sensorNoiseOptions } from '../../src/slam/index.js';

/** The engine with a map whose grid() takes `ms` more of wall time (a slow or busy machine); `slowed.calls` counts them. */
function slowGrid(engine: SlamEngine, ms: number, slowed: { calls: number }): SlamEngine {
  const map: SlamMap = {
    lines: () => engine.map.lines(),
    grid: () => {
      slowed.calls++;
      const until = performance.now() + ms;
      while (performance.now() < until) {
        // Busy: the wall clock runs, the simulation does not.
      }
      return engine.map.grid();
    },
    get version() {
      return engine.map.version;
    },
  };
  return {
    name: engine.name,
    map,
    update: (scan, odometry) => ({ ...engine.update(scan, odometry), map }),
    pose: () => engine.pose(),
    trajectory: () => engine.trajectory(),
  };
}

/** The result without the fields measured on the wall clock. */
function replayable(r: MissionResult): Record<string, unknown> {
  const out: Record<string, unknown> = { ...r };
  for (const k of WALL_CLOCK_FIELDS) delete out[k];
  return out;
}

describe('exact replays', () => {
  it('the same mission with map.grid() slowed by 100 ms a call ends the same, at the same second, along the same trajectory', async () => {
    const { scene } = narrowScenario('narrow-doors-045:3')!;
    const a = await runMission(scene, { planner: 'grid', slam: 'grid', maxSeconds: 120 });
    const slowed = { calls: 0 };
    const b = await runMission(scene, { planner: 'grid', slam: slowGrid(createSlam('grid', sensorNoiseOptions('grid', scene.noise.lidar)), 100, slowed), maxSeconds: 120 });
    expect(a.outcome).toBe('reached');
    // The planner asked for the map often enough to have been held up by seconds (compared by
    // count, not by the wall clock: a shared machine's load swings more than that).
    expect(slowed.calls * 0.1).toBeGreaterThan(3);
    expect(replayable(b)).toEqual(replayable(a));
    expect(b.trueTrajectory).toEqual(a.trueTrajectory);
  }, 120_000);

  for (const slam of ['grid', 'seed'] as const) {
    it(`a view fetching the ${slam} SLAM's map at its own moments changes nothing`, async () => {
      // The web app draws the map on the wall clock: here, at steps a seeded coin picks.
      const { scene } = narrowScenario('narrow-maze-045:2')!;
      const a = await runMission(scene, { planner: 'grid', slam, maxSeconds: 40 });
      const coin = new Rng(99);
      let fetched = 0;
      const b = await runMission(scene, {
        planner: 'grid',
        slam,
        maxSeconds: 40,
        onStep: (_f, map) => {
          if (coin.chance(0.3)) {
            map.grid();
            fetched++;
          }
        },
      });
      expect(fetched).toBeGreaterThan(10);
      expect(replayable(b)).toEqual(replayable(a));
      expect(b.trueTrajectory).toEqual(a.trueTrajectory);
    }, 120_000);
  }
});
