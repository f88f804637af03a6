/**
 * A carried robot in a hall that looks alike turned round (issue 10, `rumbo bench faults`'
 * long-range hall, `kidnap` seed 1): three carries along a lane find no place the scans can tell
 * apart from its neighbours (the lane is alike along its axis), and each starts a new map
 * segment. The third, driven back west along the upper lane, looks like the lower lane driven
 * east: the global search matched segment 0 there at 0.91 on walls, a second scan a metre on
 * confirmed it at 0.80, and the segments were joined 19 m off and 177° turned; the run ended
 * with an ATE of 5.95 m against the odometry's 1.67. The maps behind the two segments say what
 * the two scans could not: placed by that join, 14 % of their walls stand on the other's free
 * floor. (Since rivals across segments must match too, the segments are joined right before
 * the twin comes up: 0.63 m.)
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { loadLog, odometryScore, type LoadedLog } from '../../../bench/_grid-common.js';
import { scoreTrajectory } from '../../../src/eval/index.js';
import { longRangeLog } from '../../../bench/faults.js';
import { DeskewingSlam } from '../../../src/slam/deskewing.js';
import { GridSlam } from '../../../src/slam/grid/index.js';
import { createSlam } from '../../../src/slam/index.js';
import { StallSmoother } from '../../../src/slam/stall-smoother.js';

let log: LoadedLog;

beforeAll(async () => {
  const out = join(mkdtempSync(join(tmpdir(), 'rumbo-lookalike-')), 'sim-long-kidnap-1.log');
  await longRangeLog(out, 'kidnap', 1);
  log = await loadLog(out);
}, 120_000);

describe('joining map segments in a building that repeats itself', () => {
  it('ends no worse than the odometry', () => {
    const slam = createSlam('grid');
    for (let i = 0; i < log.scans.length; i++) slam.update(log.scans[i]!, log.odometry[i]!);
    expect(scoreTrajectory(slam.trajectory(), log.truth).ate.rmse).toBeLessThan(odometryScore(log).ate.rmse);
  }, 120_000);

  it('refuses the join at the turned twin when it comes up', () => {
    // With rivals judged by score alone across segments (the eleventh round's rule), segment 3
    // is not joined where it truly is before the twin comes up; the maps must refuse the twin.
    // And the odometry's travel held where it put it (until the eighteenth round): turned with the
    // matched heading (the default) this run's segments are placed otherwise, and no twin comes up.
    // createSlam('grid')'s stack, with a hand on the engine inside.
    const grid = new GridSlam({ rivalAcrossParts: 'score', odomTravel: 'fixed' });
    const slam = new StallSmoother(new DeskewingSlam(grid));
    const refused: string[] = [];
    for (let i = 0; i < log.scans.length; i++) {
      const note = slam.update(log.scans[i]!, log.odometry[i]!).info.note;
      if (note?.includes('look alike here')) refused.push(note);
    }
    expect(grid.closureStats['maps-disagree']).toBeGreaterThan(0);
    // The user hears of it: which segments, and how badly their maps disagree.
    expect(refused.length).toBeGreaterThan(0);
    expect(refused[0]).toMatch(/map segments \d+ and \d+ look alike here, but their maps disagree \(\d+ % of the walls/);
    expect(scoreTrajectory(slam.trajectory(), log.truth).ate.rmse).toBeLessThan(odometryScore(log).ate.rmse);
  }, 120_000);
});
