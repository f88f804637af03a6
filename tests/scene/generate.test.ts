import { describe, expect, it } from 'vitest';
import { generateRoomGrid } from '../../src/scene/generate.js';
import { World } from '../../src/sim/world.js';
import { isReachable } from '../../src/sim/reachable.js';

describe('generateRoomGrid', () => {
  it('makes exactly the wall count asked for, the same for the same seed', () => {
    const a = generateRoomGrid({ seed: 4, walls: 2000 });
    expect(a.walls.length).toBe(2000);
    expect(generateRoomGrid({ seed: 4, walls: 2000 }).walls).toEqual(a.walls);
    expect(generateRoomGrid({ seed: 5, walls: 2000 }).walls).not.toEqual(a.walls);
    expect(generateRoomGrid({ seed: 4, walls: 40 }).walls.length).toBe(40);
    expect(generateRoomGrid({ seed: 4, walls: 43 }).walls.length).toBe(43); // boxes, then single boards
    expect(() => generateRoomGrid({ seed: 4, walls: 10, roomsPerSide: 5 })).toThrow(/need \d+ walls/);
  });

  it('keeps every room connected: the goal in the far corner room is reachable', () => {
    const s = generateRoomGrid({ seed: 2, walls: 600 });
    const world = new World(s.walls);
    expect(world.circleHitsWall(s.start.x, s.start.y, s.robot.bodyRadius)).toBe(-1);
    expect(isReachable(world, s.start, s.goal, s.robot.bodyRadius, { resolution: 0.1 })).toBe(true);
  });
});
