import { describe, expect, it } from 'vitest';
import { getPreset } from '../../src/scene/presets.js';
import { runMission } from '../../src/pilot/mission.js';
import { parseCarmenText } from '../../src/io/carmen/reader.js';
import { formatCarmenRecord } from '../../src/io/carmen/format.js';
import type { CarmenRecord } from '../../src/io/carmen/types.js';
import { getScenario } from '../../src/scene/scenarios.js';

describe('runMission (SimRobot + SLAM + planner under the Pilot)', () => {
  it('GridPlanner with GridSlam reaches the seed-floor goal with no collision, near the shortest path, and logs the run', async () => {
    const scene = getPreset('seed-floor')!;
    const recs: CarmenRecord[] = [];
    const r = await runMission(scene, { planner: 'grid', slam: 'grid', seed: 3, maxSeconds: 240, log: (rec) => recs.push(rec) });
    expect(r.outcome).toBe('reached');
    expect(r.collisions).toBe(0);
    expect(r.finalGoalDistanceM).toBeLessThan(0.25);
    expect(r.pathLengthM / r.shortestPathM!).toBeLessThan(1.3);
    expect(r.ateRmseM).toBeLessThan(r.odometryAteRmseM + 0.02);
    // The log reads back: one TRUEPOS per scan, true poses in the world frame starting at scene.start.
    const back = await parseCarmenText(recs.map(formatCarmenRecord).join('\n') + '\n');
    const truePos = back.filter((x) => x.type === 'TRUEPOS');
    expect(truePos).toHaveLength(r.steps);
    const first = truePos[0]!;
    if (first.type === 'TRUEPOS') expect(Math.hypot(first.truePose.x - scene.start.x, first.truePose.y - scene.start.y)).toBeLessThan(0.05);
    expect(back.filter((x) => x.type === 'ROBOTLASER1')).toHaveLength(r.steps);
  });
  it('replays exactly from the same seed', async () => {
    const { scene } = getScenario('u-trap');
    const a = await runMission(scene, { planner: 'grid', slam: 'oracle', seed: 9, maxSeconds: 60 });
    const b = await runMission(scene, { planner: 'grid', slam: 'oracle', seed: 9, maxSeconds: 60 });
    expect(b.trueTrajectory).toEqual(a.trueTrajectory);
    expect(b.outcome).toBe(a.outcome);
  });
});
