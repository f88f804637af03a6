import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { Simulator } from '../../src/sim/simulator.js';
import { getPreset } from '../../src/scene/presets.js';

describe('the body never overlaps a wall', () => {
  it('under random wheel commands at top speed on every preset', () => {
    const scenes = (['seed-floor', 'office', 'maze'] as const).map((n) => {
      const s = getPreset(n)!;
      // Hard accelerations and a fast robot make every tick a long, curved move.
      return { ...s, robot: { ...s.robot, maxWheelSpeed: 1.5, maxWheelAccel: 50 } };
    });
    let contacts = 0;
    fc.assert(
      fc.property(
        fc.integer({ min: 0, max: 2 }),
        // Speeds in mm/s: fc.double favours tiny magnitudes, which would rarely reach a wall.
        fc.array(fc.tuple(fc.integer({ min: -1500, max: 1500 }), fc.integer({ min: -1500, max: 1500 }), fc.integer({ min: 5, max: 150 })), {
          minLength: 1,
          maxLength: 12,
        }),
        (k, cmds) => {
          const sim = new Simulator(scenes[k]!, { physicsHz: 50 });
          const r = sim.robot.bodyRadius;
          for (const [left, right, ticks] of cmds) {
            sim.setWheels({ left: left / 1000, right: right / 1000 });
            for (let i = 0; i < ticks; i++) {
              sim.step();
              const p = sim.truePose;
              expect(sim.world.nearestWallDistance(p.x, p.y)).toBeGreaterThan(r - 1e-9);
            }
          }
          contacts += sim.collisions;
        },
      ),
      { numRuns: 60 },
    );
    expect(contacts).toBeGreaterThan(30); // the runs did hit walls, many times
  });
});
