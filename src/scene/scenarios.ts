/**
 * Generated test scenes for the planners (complete Scenes, defaults from ./defaults.ts):
 * each one a classic way for a planner to fail.
 * - `rooms-doors`: a 3 × 2 grid of 3 m rooms whose doors are staggered, so the route zigzags.
 * - `u-trap`: a U-shaped obstacle opening towards the start with the goal behind it (the
 *   bug planner's trap: the straight line leads into the cup).
 * - `maze-6x6`: a 6 × 6 perfect maze of 1.2 m cells (seeded, fixed).
 * - `long-corridor`: 18 m of 1.2 m corridor with side rooms: the goal at the far end, more
 *   than the laser's 6 m away, so it is planned through unknown space.
 * - `enclosed-goal`: the goal in a room without a door: it must be reported unreachable.
 * `reachable` says what the planner should conclude.
 */
import type { Point2, Pose2 } from '../core/pose.js';
import { makeScene } from './defaults.js';
import { mazeWalls } from './maze.js';
import type { Scene, Wall } from './types.js';
import { box, hWall, vWall } from './walls.js';

export interface Scenario {
  name: ScenarioName;
  scene: Scene;
  /** Whether the goal can be reached (the enclosed goal cannot). */
  reachable: boolean;
}

function scene(name: string, walls: Wall[], start: Pose2, goal: Point2): Scene {
  return makeScene({ name, walls, start, goal, seed: 1 });
}

const BUILDERS = {
  'rooms-doors': (): Scenario => {
    // Rooms (col, row) of 3 m; vertical walls at x = 3, 6; horizontal at y = 3.
    const walls: Wall[] = [
      ...box(0, 0, 9, 6),
      ...vWall(3, 0, 6, [
        [2.0, 2.9],
        [3.2, 4.1],
      ]),
      ...vWall(6, 0, 6, [
        [0.2, 1.1],
        [4.9, 5.8],
      ]),
      ...hWall(3, 0, 9, [
        [0.3, 1.2],
        [4.0, 4.9],
        [7.8, 8.7],
      ]),
    ];
    return { name: 'rooms-doors', scene: scene('Rooms with doors', walls, { x: 1.5, y: 1.5, theta: 0 }, { x: 7.5, y: 4.5 }), reachable: true };
  },
  'u-trap': (): Scenario => {
    const walls: Wall[] = [...box(0, 0, 9, 6), ...hWall(1.8, 3, 5.5), ...vWall(5.5, 1.8, 4.2), ...hWall(4.2, 3, 5.5)];
    return { name: 'u-trap', scene: scene('U-shaped trap', walls, { x: 1.2, y: 3, theta: 0 }, { x: 7.5, y: 3 }), reachable: true };
  },
  'maze-6x6': (): Scenario => {
    const walls = mazeWalls({ cols: 6, rows: 6, cell: 1.2, seed: 7 });
    return { name: 'maze-6x6', scene: scene('Maze 6×6', walls, { x: 0.6, y: 0.6, theta: 0 }, { x: 6.6, y: 6.6 }), reachable: true };
  },
  'long-corridor': (): Scenario => {
    const walls: Wall[] = [
      ...hWall(0, 0, 18),
      ...vWall(18, 0, 1.2),
      ...vWall(0, 0, 1.2),
      // Upper side: side rooms 3 m deep with 0.9 m doors every 4.5 m.
      ...hWall(1.2, 0, 18, [
        [3.0, 3.9],
        [7.5, 8.4],
        [12.0, 12.9],
      ]),
      ...vWall(4.5, 1.2, 4.2),
      ...vWall(9.0, 1.2, 4.2),
      ...vWall(13.5, 1.2, 4.2),
      ...hWall(4.2, 0, 13.5),
      ...vWall(0, 1.2, 4.2),
    ];
    return { name: 'long-corridor', scene: scene('Long corridor', walls, { x: 0.6, y: 0.6, theta: 0 }, { x: 17.3, y: 0.6 }), reachable: true };
  },
  'enclosed-goal': (): Scenario => {
    const walls: Wall[] = [
      ...box(0, 0, 9, 5),
      // The goal's room [6, 9] × [0, 5] has no door.
      ...vWall(6, 0, 5),
      // Clutter in the robot's room so the map takes some exploring.
      ...box(2.5, 2, 3.5, 3),
    ];
    return { name: 'enclosed-goal', scene: scene('Enclosed goal', walls, { x: 1, y: 1, theta: 0 }, { x: 7.5, y: 2.5 }), reachable: false };
  },
} as const;

export type ScenarioName = keyof typeof BUILDERS;
export const SCENARIO_NAMES: readonly ScenarioName[] = Object.freeze(Object.keys(BUILDERS) as ScenarioName[]);

export function isScenarioName(n: string): n is ScenarioName {
  return Object.prototype.hasOwnProperty.call(BUILDERS, n);
}

export function getScenario(name: ScenarioName): Scenario {
  return BUILDERS[name]();
}
