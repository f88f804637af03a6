import { pickWall } from '../../src/ui/editor/hit-test.js';

/** The wall nearest a click just above the second of two walls. */
export function hitTestFixture(): number {
  return pickWall(
    [
      [0, 0, 1, 0],
      [0, 1, 1, 1],
    ],
    { x: 0.5, y: 1.03 },
    0.05,
  );
}
