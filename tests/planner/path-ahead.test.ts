import { describe, expect, it } from 'vitest';
import type { Point2 } from '../../src/core/pose.js';
import { pathAhead } from '../../src/planner/grid-tiers.js';

const close = (got: Point2[], want: Point2[]) => {
  expect(got).toHaveLength(want.length);
  got.forEach((p, k) => {
    expect(p.x, `point ${k} x`).toBeCloseTo(want[k]!.x, 9);
    expect(p.y, `point ${k} y`).toBeCloseTo(want[k]!.y, 9);
  });
};

describe('pathAhead', () => {
  // A path with legs of 5 m (a 3-4-5 triangle's hypotenuse), 2 m and 3 m, off the origin.
  const path = [{ x: 1, y: 2 }, { x: 4, y: 6 }, { x: 4, y: 8 }, { x: 1, y: 8 }];
  const robot = { x: 1.3, y: 2.4 };

  it('starts at the robot and goes on from the end of its segment', () => {
    close(pathAhead(robot, path, 0, 0), [robot, path[1]!, path[2]!, path[3]!]);
    close(pathAhead({ x: 4, y: 6.5 }, path, 1, 0), [{ x: 4, y: 6.5 }, path[2]!, path[3]!]);
  });

  it('skips `skip` metres along it, cutting the leg it ends in', () => {
    // From the robot to (4, 6) is 4.5 m along the same direction (0.6, 0.8).
    close(pathAhead(robot, path, 0, 1.5), [{ x: 1.3 + 0.9, y: 2.4 + 1.2 }, path[1]!, path[2]!, path[3]!]);
    // 4.5 m to the corner, then 1 m up the 2 m leg.
    close(pathAhead(robot, path, 0, 5.5), [{ x: 4, y: 7 }, path[2]!, path[3]!]);
    // Into the last leg, which runs in −x.
    close(pathAhead(robot, path, 0, 4.5 + 2 + 1.25), [{ x: 2.75, y: 8 }, path[3]!]);
  });

  it('skipping exactly to a corner starts at the corner, once', () => {
    close(pathAhead(robot, path, 0, 4.5), [path[1]!, path[2]!, path[3]!]);
    close(pathAhead(robot, path, 0, 6.5), [path[2]!, path[3]!]);
  });

  it('skipping past the end leaves the end alone', () => {
    close(pathAhead(robot, path, 0, 100), [path[3]!]);
    close(pathAhead({ x: 4, y: 8 }, path, 2, 0.5), [{ x: 3.5, y: 8 }, path[3]!]);
    close(pathAhead(robot, [path[0]!], 0, 1), [robot]);
  });
});
