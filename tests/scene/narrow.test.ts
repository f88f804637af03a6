import { describe, expect, it } from 'vitest';
import { isNarrowName, NARROW_SET, NARROW_WIDTH_RANGE, narrowScenario } from '../../src/scene/narrow.js';
import { parseScene, serializeScene } from '../../src/io/scene/parse.js';
import { World } from '../../src/sim/world.js';
import { isReachable } from '../../src/sim/reachable.js';

/** The flood fill is conservative by half a cell: 2 cm cells, 3 cm either side of the width. */
const REACH = { resolution: 0.02 };
const SLACK = 0.03;

describe('generated narrow scenes', () => {
  it('put the goal behind passages of exactly the width they say (or, closed, behind gaps the robot cannot pass)', () => {
    for (const name of NARROW_SET) {
      for (let seed = 1; seed <= 6; seed++) {
        const s = narrowScenario(`${name}:${seed}`)!;
        const world = new World(s.scene.walls);
        const { start, goal } = s.scene;
        const label = `${s.name}: ${s.scene.name}`;
        if (s.reachable) {
          expect(isReachable(world, start, goal, s.passageM / 2 - SLACK, REACH), label).toBe(true);
          expect(isReachable(world, start, goal, s.passageM / 2 + SLACK, REACH), label).toBe(false);
        } else {
          // 0.25 m gaps: not even a disc of 0.28 m passes, let alone the 0.30 m robot.
          expect(isReachable(world, start, goal, 0.14, REACH), label).toBe(false);
          expect(s.passageM).toBe(0.25);
        }
        // Start and goal are in the open, clear of every wall by more than the robot's radius.
        expect(world.nearestWallDistance(start.x, start.y), label).toBeGreaterThan(s.scene.robot.bodyRadius + 0.1);
        expect(world.nearestWallDistance(goal.x, goal.y), label).toBeGreaterThan(s.scene.robot.bodyRadius + 0.1);
      }
    }
  });

  it('draw widths from the range, 0.45 m for -045, and another layout for another seed', () => {
    const widths = new Set<number>();
    for (let seed = 1; seed <= 10; seed++) {
      const w = narrowScenario(`narrow-doors:${seed}`)!.passageM;
      expect(w).toBeGreaterThanOrEqual(NARROW_WIDTH_RANGE[0]);
      expect(w).toBeLessThanOrEqual(NARROW_WIDTH_RANGE[1]);
      widths.add(w);
      expect(narrowScenario(`narrow-doors-045:${seed}`)!.passageM).toBe(0.45);
    }
    expect(widths.size).toBeGreaterThan(5);
    expect(narrowScenario('narrow-maze:3')!.scene.walls).not.toEqual(narrowScenario('narrow-maze:4')!.scene.walls);
    // The same name is the same scene, and the seed is the scene's noise seed too.
    expect(narrowScenario('narrow-clutter:5')!.scene).toEqual(narrowScenario('narrow-clutter:5')!.scene);
    expect(narrowScenario('narrow-clutter:5')!.scene.seed).toBe(5);
    expect(narrowScenario('narrow-clutter')!.scene).toEqual(narrowScenario('narrow-clutter:1')!.scene);
  });

  it('are named family[-045][:seed], and nothing else', () => {
    for (const ok of ['narrow-maze', 'narrow-doors-045', 'narrow-furniture:12', 'narrow-clutter-045:4294967295', 'narrow-closed:3']) expect(isNarrowName(ok), ok).toBe(true);
    for (const bad of ['narrow', 'narrow-closed-045', 'narrow-doors:', 'narrow-doors:-1', 'narrow-doors:4294967296', 'narrow-doors-050', 'Narrow-doors', 'narrow-doors:1x']) {
      expect(isNarrowName(bad), bad).toBe(false);
      expect(narrowScenario(bad), bad).toBeUndefined();
    }
  });

  it('are valid rumbo-scene files', () => {
    for (const name of NARROW_SET) {
      const s = narrowScenario(`${name}:2`)!.scene;
      const back = parseScene(serializeScene(s));
      expect(back.ok, name).toBe(true);
      if (back.ok) expect(back.scene).toEqual(s);
    }
  });
});
