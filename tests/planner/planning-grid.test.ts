/**
 * toPlanningGrid / cellIndex / addObstaclePoint / cellCentre: the grid the planner searches.
 * What it covers (the known cells' bounds, grown by the pose and goals and the padding, aligned
 * to the map's cells), how it resamples (an obstacle is never lost, the free and occupied
 * thresholds exactly at their values), and the cell budget: a goal beyond it is reached only
 * BEYOND_MAP_M past the map and the robot, and a map larger than it becomes a window around the
 * robot (a long narrow one keeps its width, a wide one its height, a large one a square),
 * without map cells outside the window wrapping into its other rows. Every expected box is
 * worked out by hand from the inputs; the coordinates are multiples of powers of two so that
 * the arithmetic is exact, except in three tests at the real 5 cm cells, which check that the budget
 * rules hold there to the cell too.
 */
import { describe, expect, it } from 'vitest';
import type { OccupancyGrid } from '../../src/core/types.js';
import {
  addObstaclePoint,
  BEYOND_MAP_M,
  cellCentre,
  cellIndex,
  DEFAULT_PLANNING_GRID,
  FREE,
  OCCUPIED,
  toPlanningGrid,
  UNKNOWN,
  type PlanningGrid,
  type PlanningGridOptions,
} from '../../src/planner/planning-grid.js';

/** A map of `width` × `height` cells all `fill`, then `cells` [cx, cy, value] set. */
function map(resolution: number, originX: number, originY: number, width: number, height: number, fill: number, cells: [number, number, number][] = []): OccupancyGrid {
  const data = new Int8Array(width * height).fill(fill);
  for (const [cx, cy, v] of cells) data[cy * width + cx] = v;
  return { resolution, originX, originY, width, height, data };
}

function options(resolution: number, padding: number, maxCells?: number): PlanningGridOptions {
  return { resolution, occupiedThreshold: 65, freeThreshold: 20, padding, ...(maxCells === undefined ? {} : { maxCells }) };
}

/** The grid's frame: [originX, originY, width, height, resolution]. */
const frame = (g: PlanningGrid): number[] => [g.originX, g.originY, g.width, g.height, g.resolution];

const at = (g: PlanningGrid, cx: number, cy: number): number => g.state[cy * g.width + cx]!;

/** The grid's states as rows of text, top row first: '.' free, '?' unknown, '#' occupied. */
function rows(g: PlanningGrid): string[] {
  const out: string[] = [];
  for (let cy = g.height - 1; cy >= 0; cy--) {
    let s = '';
    for (let cx = 0; cx < g.width; cx++) s += '.?#'[at(g, cx, cy)];
    out.push(s);
  }
  return out;
}

describe('toPlanningGrid: what it covers', () => {
  it('covers the known cells (not the unknown margin of the map array) plus the padding, aligned to the map cells', () => {
    // 6 × 5 cells of 0.5 m from (1, 2); known: row 1 columns 1–4, row 3 columns 2–3 (rows 0, 2, 4 unknown).
    // Known bounds: x 1 + 1·0.5 = 1.5 … 1 + 5·0.5 = 3.5, y 2 + 1·0.5 = 2.5 … 2 + 4·0.5 = 4.
    const m = map(0.5, 1, 2, 6, 5, -1, [
      [1, 1, 0], [2, 1, 0], [3, 1, 100], [4, 1, 0],
      [2, 3, 0], [3, 3, 0],
    ]);
    // Padding 1 m: x 0.5 … 4.5 (8 cells), y 1.5 … 5 (7 cells).
    const g = toPlanningGrid(m, [{ x: 2.25, y: 3.25 }], options(0.5, 1));
    expect(frame(g)).toEqual([0.5, 1.5, 8, 7, 0.5]);
    expect(rows(g)).toEqual([
      '????????',
      '????????',
      '???..???',
      '????????',
      '??..#.??',
      '????????',
      '????????',
    ]);
    expect(g.points.size).toBe(0);
  });

  it('starts the grid on a map cell boundary even when the padding does not end on one', () => {
    // Known 1 … 2 × 1 … 2 (cells of 0.5 m from (0, 0)); padding 0.25: box 0.75 … 2.25.
    const m = map(0.5, 0, 0, 6, 6, -1, [[2, 2, 0], [3, 2, 0], [2, 3, 0], [3, 3, 0]]);
    const g = toPlanningGrid(m, [], options(0.5, 0.25));
    // First cell at 0.5, ceil((2.25 − 0.5) / 0.5) = 4 cells.
    expect(frame(g)).toEqual([0.5, 0.5, 4, 4, 0.5]);
    expect(rows(g)).toEqual(['????', '?..?', '?..?', '????']);
  });

  it('counts a map known only in its first column by that column alone', () => {
    // 3 × 2 cells of 1 m from (0, 0), column 0 known: bounds 0 … 1 × 0 … 2.
    const m = map(1, 0, 0, 3, 2, -1, [[0, 0, 0], [0, 1, 100]]);
    const g = toPlanningGrid(m, [{ x: 0.5, y: 0.5 }], options(1, 0));
    expect(frame(g)).toEqual([0, 0, 1, 2, 1]);
    expect(rows(g)).toEqual(['#', '.']);
  });

  it('grows to the pose and goals on every side, padded', () => {
    // Known 0 … 2 × 0 … 2; robot at (−3.5, 1), goal at (5.5, 4.5) and a waypoint at (1, −2.5).
    const m = map(1, 0, 0, 2, 2, 0);
    const g = toPlanningGrid(m, [{ x: -3.5, y: 1 }, { x: 5.5, y: 4.5 }, { x: 1, y: -2.5 }], options(1, 1));
    // Box −4.5 … 6.5 × −3.5 … 5.5: cells from (−5, −4), 12 × 10.
    expect(frame(g)).toEqual([-5, -4, 12, 10, 1]);
    expect(at(g, 5, 4)).toBe(FREE);
    expect(at(g, 6, 5)).toBe(FREE);
    expect(g.state.reduce((n, s) => n + (s === FREE ? 1 : 0), 0)).toBe(4);
  });

  it('covers only the poses and their padding when nothing is known yet', () => {
    const m = map(1, 0, 0, 4, 4, -1);
    const g = toPlanningGrid(m, [{ x: 10.5, y: 10.5 }], options(1, 1));
    // Box 9.5 … 11.5 on both axes: cells from 9, three of them.
    expect(frame(g)).toEqual([9, 9, 3, 3, 1]);
    expect(g.state.every((s) => s === UNKNOWN)).toBe(true);
  });

  it('uses the planning resolution for an empty map, whatever its own resolution', () => {
    const m: OccupancyGrid = { resolution: 2, originX: 0, originY: 0, width: 0, height: 0, data: new Int8Array(0) };
    const g = toPlanningGrid(m, [{ x: 1, y: 1 }], options(0.5, 0.5));
    // Box 0.5 … 1.5: two cells of 0.5 m.
    expect(frame(g)).toEqual([0.5, 0.5, 2, 2, 0.5]);
  });

  it('is never finer than the map', () => {
    const m = map(0.5, 0, 0, 2, 2, 0);
    const g = toPlanningGrid(m, [], options(0.25, 0));
    expect(frame(g)).toEqual([0, 0, 2, 2, 0.5]);
    expect(rows(g)).toEqual(['..', '..']);
  });

  it('covers a goal far beyond the map when there is no cell budget', () => {
    const m = map(1, 0, 0, 2, 2, 0);
    const g = toPlanningGrid(m, [{ x: 1, y: 1 }, { x: 100.5, y: 1 }], options(1, 0.5));
    // Box −0.5 … 101 × −0.5 … 2.5.
    expect(frame(g)).toEqual([-1, -1, 102, 4, 1]);
  });
});

describe('toPlanningGrid: resampling', () => {
  // 8 × 2 map cells of 0.5 m → 4 planning cells of 1 m, each pooling 2 × 2 map cells.
  const m = map(0.5, 0, 0, 8, 2, -1, [
    [0, 0, 65], [1, 0, 0], [0, 1, 0], [1, 1, 0], // an obstacle exactly at the threshold among free cells
    [2, 0, 64], [3, 0, 20], // just below occupied and exactly at the free threshold: neither
    [4, 0, 19], // just below the free threshold
    [6, 0, 0], [7, 1, 100], // free first, then an obstacle
  ]);
  const g = toPlanningGrid(m, [], options(1, 0));

  it('pools the map cells into planning cells aligned with them', () => {
    expect(frame(g)).toEqual([0, 0, 4, 1, 1]);
  });

  it('marks a cell occupied when any map cell in it is at or above the occupied threshold, whatever comes after', () => {
    expect(at(g, 0, 0)).toBe(OCCUPIED);
    expect(at(g, 3, 0)).toBe(OCCUPIED);
  });

  it('marks a cell free only below the free threshold; between the thresholds it stays unknown', () => {
    expect(at(g, 1, 0)).toBe(UNKNOWN);
    expect(at(g, 2, 0)).toBe(FREE);
  });
});

describe('toPlanningGrid: a goal beyond the cell budget', () => {
  // Known 2 … 3 on both axes (2 × 2 cells of 0.5 m), the robot in it, padding 0.5.
  const m = map(0.5, 2, 2, 2, 2, 0);
  const robot = { x: 2.5, y: 2.5 };

  it('covers the goal whole when the box fits the budget exactly', () => {
    // Goal at x 16: box 1.5 … 16.5 × 1.5 … 3.5 = 15 m × 2 m = 30 m² = 120 cells of 0.25 m².
    const g = toPlanningGrid(m, [robot, { x: 16, y: 2.5 }], options(0.5, 0.5, 120));
    expect(frame(g)).toEqual([1.5, 1.5, 30, 4, 0.5]);
    expect(g.width * g.height).toBe(120);
  });

  it('past the budget, reaches only BEYOND_MAP_M past the map toward the goal', () => {
    expect(BEYOND_MAP_M).toBe(10);
    // One cell over: the goal is taken as (3 + 10, 2.5); box 1.5 … 13.5 × 1.5 … 3.5 (24 × 4 cells, within budget).
    const g = toPlanningGrid(m, [robot, { x: 16, y: 2.5 }], options(0.5, 0.5, 119));
    expect(frame(g)).toEqual([1.5, 1.5, 24, 4, 0.5]);
  });

  it('reaches BEYOND_MAP_M toward goals on each side', () => {
    // Goals 400 m out on all four sides: each taken at 10 m past the map, box −8.5 … 13.5 on both axes
    // (22 m × 22 m = 484 m², under the 2000 · 0.25 = 500 m² budget).
    const far = [{ x: 400, y: 2.5 }, { x: -400, y: 2.5 }, { x: 2.5, y: 400 }, { x: 2.5, y: -400 }];
    const g = toPlanningGrid(m, [robot, ...far], options(0.5, 0.5, 2000));
    expect(frame(g)).toEqual([-8.5, -8.5, 44, 44, 0.5]);
    // Each side on its own.
    expect(frame(toPlanningGrid(m, [robot, far[0]!], options(0.5, 0.5, 2000)))).toEqual([1.5, 1.5, 24, 4, 0.5]);
    expect(frame(toPlanningGrid(m, [robot, far[1]!], options(0.5, 0.5, 2000)))).toEqual([-8.5, 1.5, 24, 4, 0.5]);
    expect(frame(toPlanningGrid(m, [robot, far[2]!], options(0.5, 0.5, 2000)))).toEqual([1.5, 1.5, 4, 24, 0.5]);
    expect(frame(toPlanningGrid(m, [robot, far[3]!], options(0.5, 0.5, 2000)))).toEqual([1.5, -8.5, 4, 24, 0.5]);
  });

  it('reaches from the robot too when it stands outside the map', () => {
    // Robot at (−4.5, 2.5), goal 400 m east: the reach is −14.5 … 13 in x, the goal taken at x 13.
    const g = toPlanningGrid(m, [{ x: -4.5, y: 2.5 }, { x: 400, y: 2.5 }], options(0.5, 0.5, 2000));
    // Box −5 … 13.5 × 1.5 … 3.5.
    expect(frame(g)).toEqual([-5, 1.5, 37, 4, 0.5]);
  });
});

describe('toPlanningGrid: a map larger than the cell budget', () => {
  // Budget 40 cells of 1 m: 40 m², side √40 ≈ 6.32 m. All maps free, padding 0.

  it('keeps a long narrow map its width and crops its length around the robot', () => {
    // 4 m × 20 m from (−2, −10): 4 ≤ √40, so the window is 4 m × 10 m.
    const m = map(1, -2, -10, 4, 20, 0);
    const o = options(1, 0, 40);
    // Robot in the middle: −5 … 5.
    expect(frame(toPlanningGrid(m, [{ x: 0.5, y: 0 }], o))).toEqual([-2, -5, 4, 10, 1]);
    // Near the top end: the window stops at it, 0 … 10.
    expect(frame(toPlanningGrid(m, [{ x: 0.5, y: 8 }], o))).toEqual([-2, 0, 4, 10, 1]);
    // Near the bottom end: −10 … 0.
    expect(frame(toPlanningGrid(m, [{ x: 0.5, y: -9 }], o))).toEqual([-2, -10, 4, 10, 1]);
  });

  it('keeps a wide short map its height and crops its width around the robot, no cell outside wrapping into another row', () => {
    // 20 m × 4 m from (−10, −2) with walls in the columns just outside the window (x −6 … −5 and 5 … 6).
    const walls: [number, number, number][] = [];
    for (let cy = 0; cy < 4; cy++) walls.push([4, cy, 100], [15, cy, 100]);
    const m = map(1, -10, -2, 20, 4, 0, walls);
    const o = options(1, 0, 40);
    // Robot in the middle: window −5 … 5 × −2 … 2, all of it free.
    const g = toPlanningGrid(m, [{ x: 0, y: 0.5 }], o);
    expect(frame(g)).toEqual([-5, -2, 10, 4, 1]);
    expect(g.state.every((s) => s === FREE)).toBe(true);
    // Near the right end: 0 … 10, the wall at 5 … 6 inside it.
    const r = toPlanningGrid(m, [{ x: 8, y: 0.5 }], o);
    expect(frame(r)).toEqual([0, -2, 10, 4, 1]);
    expect(rows(r)).toEqual(Array(4).fill('.....#....'));
    // Near the left end: −10 … 0, the wall at −6 … −5 inside it.
    const l = toPlanningGrid(m, [{ x: -9, y: 0.5 }], o);
    expect(frame(l)).toEqual([-10, -2, 10, 4, 1]);
    expect(rows(l)).toEqual(Array(4).fill('....#.....'));
  });

  it('crops a map large both ways to a square around the robot', () => {
    // 20 m × 20 m from (−10, −10), budget 36 cells: a 6 m square.
    const m = map(1, -10, -10, 20, 20, 0);
    expect(frame(toPlanningGrid(m, [{ x: 0, y: 0 }], options(1, 0, 36)))).toEqual([-3, -3, 6, 6, 1]);
    expect(frame(toPlanningGrid(m, [{ x: 9, y: -9 }], options(1, 0, 36)))).toEqual([4, -10, 6, 6, 1]);
  });

  it('leaves a map within the budget whole', () => {
    const m = map(1, -10, -2, 20, 4, 0);
    expect(frame(toPlanningGrid(m, [{ x: 0, y: 0.5 }], options(1, 0, 80)))).toEqual([-10, -2, 20, 4, 1]);
  });

  // The same two rules at the defaults (5 cm cells, 1.5 m padding), where the metres are not exact
  // in binary: sizes at which an unneeded crop's arithmetic would move an edge by a cell.

  it('at 5 cm, leaves a map whose padded box is exactly the budget whole, within it', () => {
    // 579 × 265 cells from (−35.9, −5): padded −37.4 … −5.45 × −6.5 … 9.75, 639 × 325 = 207 675 cells.
    const m = map(0.05, -35.9, -5, 579, 265, 0);
    const g = toPlanningGrid(m, [{ x: -14.225, y: 5.825 }], { ...DEFAULT_PLANNING_GRID, maxCells: 207_675 });
    expect(g.originX).toBeCloseTo(-37.4, 9);
    expect(g.originY).toBeCloseTo(-6.5, 9);
    expect([g.width, g.height]).toEqual([639, 325]);
    expect(g.width * g.height).toBe(207_675);
  });

  it('at 5 cm, gives a map exactly as narrow as the square window a window of exactly the budget', () => {
    // 82 cells + 2 · 30 of padding = 142 = √(142²): the narrow side is the window's side, 7.1 m; the
    // long side (426 cells) is cut to it from the padded edge next to the robot, in its corner cell.
    const o = { ...DEFAULT_PLANNING_GRID, maxCells: 142 * 142 };
    const tall = toPlanningGrid(map(0.05, -10, -20, 82, 426, 0), [{ x: -9.975, y: -19.975 }], o);
    const wide = toPlanningGrid(map(0.05, -20, -10, 426, 82, 0), [{ x: -19.975, y: -9.975 }], o);
    for (const [g, x, y] of [[tall, -11.5, -21.5], [wide, -21.5, -11.5]] as const) {
      expect(g.originX).toBeCloseTo(x, 9);
      expect(g.originY).toBeCloseTo(y, 9);
      expect([g.width, g.height]).toEqual([142, 142]);
    }
  });

  it('at the defaults, keeps a long corridor its exact width, padding included', () => {
    // 43 × 10 134 cells from (0, −50): 2.15 m × 506.7 m, padded −1.5 … 3.65 (103 cells) × −51.5 … 458.2,
    // over the million cells. Window: 5.15 m × 2500 / 5.15 m = 485.44 m, which the robot at y 441.125
    // pushes against the top: −27.24 … 458.2, cells from −27.25, (458.2 + 27.25) / 0.05 = 9709 of them.
    const m = map(0.05, 0, -50, 43, 10_134, 0);
    const g = toPlanningGrid(m, [{ x: 1.825, y: 441.125 }], DEFAULT_PLANNING_GRID);
    expect(g.originX).toBeCloseTo(-1.5, 9);
    expect(g.originY).toBeCloseTo(-27.25, 9);
    expect([g.width, g.height]).toEqual([103, 9709]);
    // The corridor (columns 30–72) free, the padding either side of it unknown; above 456.7 (row 9679) unknown.
    expect([29, 30, 72, 73].map((cx) => at(g, cx, 0))).toEqual([UNKNOWN, FREE, FREE, UNKNOWN]);
    expect([9678, 9679].map((cy) => at(g, 40, cy))).toEqual([FREE, UNKNOWN]);
  });
});

describe('cellIndex and cellCentre', () => {
  const g: PlanningGrid = { resolution: 0.5, originX: 1, originY: 2, width: 4, height: 3, state: new Uint8Array(12), points: new Map() };

  it('indexes cells row-major from the origin', () => {
    expect(cellIndex(g, { x: 1, y: 2 })).toBe(0);
    expect(cellIndex(g, { x: 2.75, y: 2.25 })).toBe(3);
    expect(cellIndex(g, { x: 1.25, y: 3.25 })).toBe(8);
    expect(cellIndex(g, { x: 2.99, y: 3.49 })).toBe(11);
    expect(cellCentre(g, 0)).toEqual({ x: 1.25, y: 2.25 });
    expect(cellCentre(g, 6)).toEqual({ x: 2.25, y: 2.75 });
    expect(cellCentre(g, 11)).toEqual({ x: 2.75, y: 3.25 });
  });

  it('answers -1 just outside each edge', () => {
    expect(cellIndex(g, { x: 0.99, y: 2.25 })).toBe(-1);
    expect(cellIndex(g, { x: 3, y: 2.25 })).toBe(-1);
    expect(cellIndex(g, { x: 1.25, y: 1.99 })).toBe(-1);
    expect(cellIndex(g, { x: 1.25, y: 3.5 })).toBe(-1);
    expect(cellIndex(g, { x: 3, y: 3.5 })).toBe(-1);
  });

  it('a point with a NaN or infinite coordinate is outside, and no obstacle is put there', () => {
    for (const p of [{ x: NaN, y: 2.25 }, { x: 1.25, y: NaN }, { x: Infinity, y: 2.25 }, { x: 1.25, y: -Infinity }]) expect(cellIndex(g, p)).toBe(-1);
    const h: PlanningGrid = { ...g, state: new Uint8Array(12), points: new Map() };
    expect(addObstaclePoint(h, NaN, 2.25)).toBe(false);
    expect(h.points.size).toBe(0);
    expect([...h.state].every((v) => v === 0)).toBe(true);
  });
});

describe('addObstaclePoint', () => {
  const grid = (): PlanningGrid => ({ resolution: 1, originX: 0, originY: 0, width: 3, height: 3, state: new Uint8Array(9).fill(FREE), points: new Map() });

  it('marks the cell occupied with its first point in all eight directions', () => {
    const g = grid();
    expect(addObstaclePoint(g, 0.25, 0.75)).toBe(true);
    expect(g.state[0]).toBe(OCCUPIED);
    expect(g.points.get(0)).toEqual([0.25, 0.75, 0.25, 0.75, 0.25, 0.75, 0.25, 0.75, 0.25, 0.75, 0.25, 0.75, 0.25, 0.75, 0.25, 0.75]);
    expect([...g.state].filter((s) => s === OCCUPIED)).toHaveLength(1);
  });

  it('keeps the extreme point in each of the eight directions', () => {
    const g = grid();
    const pts: [number, number][] = [
      [1.5, 1.5],
      [1.875, 1.5], // +x
      [1.125, 1.5], // −x
      [1.5, 1.875], // +y
      [1.5, 1.125], // −y
      [1.75, 1.75], // +x+y
      [1.25, 1.25], // −x−y
      [1.75, 1.25], // +x−y
      [1.25, 1.75], // −x+y
    ];
    for (const [x, y] of pts) expect(addObstaclePoint(g, x, y)).toBe(true);
    const want = [1.875, 1.5, 1.125, 1.5, 1.5, 1.875, 1.5, 1.125, 1.75, 1.75, 1.25, 1.25, 1.75, 1.25, 1.25, 1.75];
    expect(g.points.get(4)).toEqual(want);
    // A tie in +x (and beaten in every other direction) keeps the first.
    expect(addObstaclePoint(g, 1.875, 1.4375)).toBe(true);
    // A point inside all of them changes nothing.
    expect(addObstaclePoint(g, 1.5, 1.5)).toBe(true);
    expect(g.points.get(4)).toEqual(want);
    expect(g.points.size).toBe(1);
    expect(g.state[4]).toBe(OCCUPIED);
  });

  it('keeps the extremes in the other diagonal order too', () => {
    const g = grid();
    // In cell (2, 0): the +x−y point first, then the others.
    for (const [x, y] of [[2.75, 0.25], [2.25, 0.75], [2.75, 0.75], [2.25, 0.25]] as const) addObstaclePoint(g, x, y);
    expect(g.points.get(2)).toEqual([2.75, 0.25, 2.25, 0.75, 2.25, 0.75, 2.75, 0.25, 2.75, 0.75, 2.25, 0.25, 2.75, 0.25, 2.25, 0.75]);
  });

  it('starts afresh in a cell that was not occupied any more', () => {
    const g = grid();
    addObstaclePoint(g, 1.875, 1.875);
    addObstaclePoint(g, 1.125, 1.125);
    g.state[4] = FREE; // cleared since (e.g. by a newer scan)
    expect(addObstaclePoint(g, 1.5, 1.5)).toBe(true);
    expect(g.state[4]).toBe(OCCUPIED);
    expect(g.points.get(4)).toEqual(Array(8).fill([1.5, 1.5]).flat());
  });

  it('ignores a point outside the grid', () => {
    const g = grid();
    for (const [x, y] of [[-0.25, 1.5], [3, 1.5], [1.5, -0.25], [1.5, 3], [-0.25, -0.25]] as const) expect(addObstaclePoint(g, x, y)).toBe(false);
    expect(g.points.size).toBe(0);
    expect(g.state.every((s) => s === FREE)).toBe(true);
  });
});
