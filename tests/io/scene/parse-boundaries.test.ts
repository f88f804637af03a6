import { describe, expect, it } from 'vitest';
import { parseScene } from '../../../src/io/scene/parse.js';
import { formatSceneError } from '../../../src/io/scene/errors.js';

const box = (): number[][] => [
  [0, 0, 4, 0],
  [4, 0, 4, 4],
  [4, 4, 0, 4],
  [0, 4, 0, 0],
];
const errors = (v: unknown): string[] => {
  const r = parseScene(v);
  return r.ok ? [] : r.errors.map(formatSceneError);
};

describe('scene clearance checks at their boundaries', () => {
  it('names every wall the start or goal sits in, wall 0 included', () => {
    // Wall i of the box is the one nearest each of these points.
    const near = [{ x: 2, y: 0.1 }, { x: 3.9, y: 2 }, { x: 2, y: 3.9 }, { x: 0.1, y: 2 }];
    near.forEach((p, i) => {
      expect(errors({ walls: box(), start: { ...p, theta: 0 }, goal: { x: 2, y: 2 } })).toEqual([`start: inside wall ${i} (the robot's 0.15 m radius overlaps it)`]);
      expect(errors({ walls: box(), start: { x: 2, y: 2, theta: 0 }, goal: p })).toEqual([`goal: inside wall ${i} (closer than the robot's 0.15 m radius, unreachable)`]);
    });
    // A scene of one wall: index 0 is the only one there is.
    expect(errors({ walls: [[0, 0, 1, 0]], start: { x: 0.5, y: 0.05 }, goal: { x: 0.5, y: 2 } })).toEqual(["start: inside wall 0 (the robot's 0.15 m radius overlaps it)"]);
  });
  it('the robot disc may touch a wall but not overlap it; the radius is the scene robot\'s', () => {
    // 0.15 m (the default body radius) off the wall is allowed; a millimetre closer is not.
    expect(errors({ walls: box(), start: { x: 2, y: 0.15 }, goal: { x: 2, y: 2 } })).toEqual([]);
    expect(errors({ walls: box(), start: { x: 2, y: 0.149 }, goal: { x: 2, y: 2 } })).toHaveLength(1);
    // Past a wall's end the distance is to its end point, not to its line.
    expect(errors({ walls: [[0, 0, 1, 0]], start: { x: 1.12, y: 0.1 }, goal: { x: 3, y: 3 } })).toEqual([]);
    expect(errors({ walls: [[0, 0, 1, 0]], start: { x: 1.05, y: 0.1 }, goal: { x: 3, y: 3 } })).toHaveLength(1);
    const big = { walls: box(), start: { x: 2, y: 0.25 }, goal: { x: 2, y: 2 } };
    expect(errors(big)).toEqual([]);
    expect(errors({ ...big, robot: { bodyRadius: 0.3 } })).toEqual(["start: inside wall 0 (the robot's 0.3 m radius overlaps it)"]);
  });
});
