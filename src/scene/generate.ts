/**
 * Seeded generator of big scenes for benchmarks and stress tests: a grid of square rooms,
 * each interior side with one door, and box-shaped clutter in the rooms, up to an exact wall
 * count. The wall density stays that of an ordinary floor whatever the size, which is what
 * makes "ray casting cost flat in the number of walls" a fair claim.
 */
import { Rng } from '../core/rng.js';
import { makeScene } from './defaults.js';
import type { Scene, Wall } from './types.js';

export interface RoomGridOptions {
  seed: number;
  /** Exact number of walls wanted (≥ the room structure's; the rest is clutter). */
  walls: number;
  /** Rooms per side; default from the wall count (about 20 walls a room). */
  roomsPerSide?: number;
  /** Room edge [m]. */
  roomSize?: number;
  /** Door width [m]. */
  doorWidth?: number;
}

/** 4 m rooms with 0.9 m doors: an ordinary flat. */
export const DEFAULT_ROOM_SIZE = 4;
export const DEFAULT_DOOR_WIDTH = 0.9;
/** Clutter keeps this far from room walls [m] (so doors stay usable) and from room centres (start/goal). */
const CLUTTER_MARGIN = 0.7;

export function generateRoomGrid(o: RoomGridOptions): Scene {
  const rng = new Rng(o.seed);
  const size = o.roomSize ?? DEFAULT_ROOM_SIZE;
  const door = o.doorWidth ?? DEFAULT_DOOR_WIDTH;
  const n = o.roomsPerSide ?? Math.max(2, Math.round(Math.sqrt(o.walls / 20)));
  const span = n * size;
  const walls: Wall[] = [
    [0, 0, span, 0],
    [span, 0, span, span],
    [span, span, 0, span],
    [0, span, 0, 0],
  ];
  // Interior lines: each room side gets a door at a random place along it.
  for (let line = 1; line < n; line++) {
    const c = line * size;
    for (let k = 0; k < n; k++) {
      const a = k * size;
      for (const horizontal of [true, false]) {
        const d0 = a + CLUTTER_MARGIN / 2 + rng.uniform(0, size - door - CLUTTER_MARGIN);
        const d1 = d0 + door;
        walls.push(horizontal ? [a, c, d0, c] : [c, a, c, d0]);
        walls.push(horizontal ? [d1, c, a + size, c] : [c, d1, c, a + size]);
      }
    }
  }
  if (walls.length > o.walls) throw new RangeError(`${n}×${n} rooms need ${walls.length} walls, more than the ${o.walls} asked for`);
  // Clutter: boxes (4 walls) while they fit, then single boards.
  let room = 0;
  while (walls.length < o.walls) {
    const rx = (room % n) * size;
    const ry = (Math.floor(room / n) % n) * size;
    room++;
    const w = rng.uniform(0.2, 0.6);
    const h = rng.uniform(0.2, 0.6);
    let x0: number;
    let y0: number;
    do {
      x0 = rx + CLUTTER_MARGIN + rng.uniform(0, size - 2 * CLUTTER_MARGIN - w);
      y0 = ry + CLUTTER_MARGIN + rng.uniform(0, size - 2 * CLUTTER_MARGIN - h);
    } while (Math.hypot(x0 + w / 2 - rx - size / 2, y0 + h / 2 - ry - size / 2) < CLUTTER_MARGIN + 0.45);
    if (o.walls - walls.length >= 4) {
      walls.push([x0, y0, x0 + w, y0], [x0 + w, y0, x0 + w, y0 + h], [x0 + w, y0 + h, x0, y0 + h], [x0, y0 + h, x0, y0]);
    } else {
      walls.push([x0, y0, x0 + w, y0 + h]);
    }
  }
  return makeScene({
    name: `Generated ${n}×${n} rooms, ${walls.length} walls (seed ${o.seed})`,
    walls,
    start: { x: size / 2, y: size / 2, theta: 0 },
    goal: { x: span - size / 2, y: span - size / 2 },
    seed: o.seed,
  });
}
