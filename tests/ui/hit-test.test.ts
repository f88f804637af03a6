import { describe, expect, it } from 'vitest';
import { pickWall, wallsInBox } from '../../src/ui/editor/hit-test.js';

const walls: [number, number, number, number][] = [
  [0, 0, 1, 0],
  [0, 1, 1, 1],
  [3, 3, 4, 4],
];

describe('picking walls', () => {
  it('picks the nearest wall within the radius, else none', () => {
    expect(pickWall(walls, { x: 0.5, y: 1.03 }, 0.05)).toBe(1);
    expect(pickWall(walls, { x: 0.5, y: 0.04 }, 0.05)).toBe(0);
    expect(pickWall(walls, { x: 0.5, y: 0.5 }, 0.05)).toBe(-1);
    // Beyond a wall's end the distance is to the end point.
    expect(pickWall(walls, { x: 1.04, y: 0 }, 0.05)).toBe(0);
    expect(pickWall(walls, { x: 1.2, y: 0 }, 0.05)).toBe(-1);
  });

  it('box selection takes walls with both ends inside, whichever corner the drag starts from', () => {
    expect(wallsInBox(walls, { x: -0.1, y: -0.1 }, { x: 1.1, y: 1.1 })).toEqual([0, 1]);
    expect(wallsInBox(walls, { x: 1.1, y: 0.5 }, { x: -0.1, y: -0.5 })).toEqual([0]);
    expect(wallsInBox(walls, { x: 3.5, y: 3.5 }, { x: 5, y: 5 })).toEqual([]);
  });
});
