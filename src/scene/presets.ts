/**
 * Built-in scenes. Rooms are closed; every door is at least 0.6 m wide so the 0.30 m robot
 * passes with room to spare; each preset's goal is reachable from its start (tests check
 * both with a configuration-space flood fill).
 */
import type { Scene } from './types.js';
import { makeScene, type SceneSpec } from './defaults.js';
import { mazeWalls } from './maze.js';
import { box, hWall, vWall } from './walls.js';

/**
 * Three rooms and a corridor, like the thesis's simulated floor (figures 22, 26–27, 33,
 * 37–38): rooms 1–3 side by side along a corridor, each with a door onto it, and a door
 * between rooms 2 and 3, so that the straight line from room 3 to room 1 runs through room
 * 2 (the thesis's bug planner wanders into rooms on its line, figure 38). 10 m × 6 m.
 * The mission of figure 37: from room 2 to room 1.
 */
function seedFloor(): SceneSpec {
  return {
    name: 'Seed floor',
    walls: [
      ...hWall(0, 0, 10),
      ...vWall(10, 0, 6),
      ...hWall(6, 0, 10),
      ...vWall(0, 0, 6),
      // Corridor (y 0–1.5) to rooms: a 0.9 m door into each room.
      ...hWall(1.5, 0, 10, [
        [1.0, 1.9],
        [4.6, 5.5],
        [8.2, 9.1],
      ]),
      ...vWall(3.5, 1.5, 6),
      ...vWall(6.5, 1.5, 6, [[3.6, 4.5]]),
    ],
    start: { x: 5.0, y: 4.0, theta: 0 },
    goal: { x: 1.5, y: 4.5 },
    rooms: [
      { name: '1', x: 1.75, y: 3.75 },
      { name: '2', x: 5.0, y: 3.75 },
      { name: '3', x: 8.25, y: 3.75 },
      { name: 'corridor', x: 5.0, y: 0.75 },
    ],
    seed: 1,
  };
}

/**
 * An office floor, 14 m × 10 m: a 2 m corridor with a column, three offices above it, a
 * meeting room with a table and an open-plan area with desks below. Start in the meeting
 * room, goal in the far office.
 */
function office(): SceneSpec {
  return {
    name: 'Office',
    walls: [
      ...hWall(0, 0, 14),
      ...vWall(14, 0, 10),
      ...hWall(10, 0, 14),
      ...vWall(0, 0, 10),
      // Corridor y 4–6.
      ...hWall(6, 0, 14, [
        [2.0, 2.9],
        [6.5, 7.4],
        [11.0, 11.9],
      ]),
      ...hWall(4, 0, 14, [
        [4.5, 5.5],
        [8.0, 9.0],
        [12.0, 13.0],
      ]),
      ...vWall(5, 6, 10),
      ...vWall(9.5, 6, 10),
      ...vWall(6, 0, 4),
      // Clutter.
      ...box(1.5, 1.5, 4.0, 2.5), // meeting table
      ...box(7.5, 1.0, 9.0, 1.8), // desks
      ...box(10.5, 1.0, 12.0, 1.8),
      ...box(12.6, 2.4, 13.4, 3.2),
      ...box(7.0, 4.85, 7.3, 5.15), // column in the corridor
      ...box(0.5, 8.8, 2.0, 9.5), // desk in office A
      ...box(10.2, 8.6, 11.4, 9.4), // desk in office C
    ],
    start: { x: 1.0, y: 1.0, theta: 0 },
    goal: { x: 12.5, y: 7.5 },
    rooms: [
      { name: 'meeting', x: 3.0, y: 3.2 },
      { name: 'open plan', x: 10.0, y: 2.5 },
      { name: 'corridor', x: 7.0, y: 5.5 },
      { name: 'office A', x: 2.5, y: 8.0 },
      { name: 'office B', x: 7.25, y: 8.0 },
      { name: 'office C', x: 11.75, y: 7.5 },
    ],
    seed: 1,
  };
}

/** An 8 × 8 perfect maze of 1 m cells (fixed seed): start in one corner, goal in the opposite. */
function maze(): SceneSpec {
  return {
    name: 'Maze',
    walls: mazeWalls({ cols: 8, rows: 8, cell: 1, seed: 2018 }),
    start: { x: 0.5, y: 0.5, theta: 0 },
    goal: { x: 7.5, y: 7.5 },
    seed: 1,
  };
}

const PRESETS = { 'seed-floor': seedFloor, office, maze } as const;

export type PresetName = keyof typeof PRESETS;
export const PRESET_NAMES: readonly PresetName[] = Object.freeze(Object.keys(PRESETS) as PresetName[]);

export function isPresetName(name: string): name is PresetName {
  return Object.prototype.hasOwnProperty.call(PRESETS, name);
}

/** A fresh copy of the preset scene (defaults filled in), or undefined for an unknown name. */
export function getPreset(name: string): Scene | undefined {
  if (!isPresetName(name)) return undefined;
  return makeScene(PRESETS[name]());
}
