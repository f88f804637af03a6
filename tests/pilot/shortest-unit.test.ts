/**
 * The reference shortest path (src/pilot/shortest.ts) on small scenes built here, checked
 * against lengths worked out by hand: a straight line, the way round a wall's end (tangents
 * and an arc of the inflated disc), doors the disc fits through or not, enclosures, windows
 * that must grow, coarse cells for huge windows and the cell budget, and the map frame.
 * Robot defaults: body radius 0.15 m, margin 0.05 m (blocked 0.2 m), tight margin 0.035 m.
 */
import { describe, expect, it } from 'vitest';
import type { Point2, Pose2 } from '../../src/core/pose.js';
import { compose, transformPoint } from '../../src/core/pose.js';
import { makeScene } from '../../src/scene/defaults.js';
import type { Scene, Wall } from '../../src/scene/types.js';
import { MAX_SHORTEST_CELLS, MAX_SHORTEST_RESOLUTION, mapFrameOf, shortestPath } from '../../src/pilot/shortest.js';

type Result = ReturnType<typeof shortestPath>;

const room = (x0: number, y0: number, x1: number, y1: number): Wall[] => [[x0, y0, x1, y0], [x1, y0, x1, y1], [x1, y1, x0, y1], [x0, y1, x0, y0]];
const scene = (walls: Wall[], start: Point2, goal: Point2, bodyRadius?: number): Scene =>
  makeScene({ walls, start: { x: start.x, y: start.y, theta: 0 }, goal, ...(bodyRadius === undefined ? {} : { robot: { bodyRadius } }) });

/** The path's length, failing the test with planPath's reason when there is none. */
function lengthOf(r: Result): number {
  if (!r.ok) throw new Error(r.reason);
  return r.lengthM;
}

/** The grid searched, as a box [m]. */
function gridBox(r: Result): { minX: number; minY: number; maxX: number; maxY: number } {
  const g = r.costMap.grid;
  return { minX: g.originX, minY: g.originY, maxX: g.originX + g.width * g.resolution, maxY: g.originY + g.height * g.resolution };
}

/**
 * The shortest way from a to b round a disc (centre c, radius r) on the side away from a and b
 * (a wall hangs from c toward them): two tangents and the arc between their touching points.
 */
function roundEnd(a: Point2, b: Point2, c: Point2, r: number): number {
  const da = Math.hypot(a.x - c.x, a.y - c.y);
  const db = Math.hypot(b.x - c.x, b.y - c.y);
  const apart = Math.acos(((a.x - c.x) * (b.x - c.x) + (a.y - c.y) * (b.y - c.y)) / (da * db));
  const arc = 2 * Math.PI - apart - Math.acos(r / da) - Math.acos(r / db);
  return Math.sqrt(da * da - r * r) + Math.sqrt(db * db - r * r) + r * arc;
}

/** A quarter turn k times about the origin, of points and of walls. */
const turn = (k: number, p: Point2): Point2 => {
  let { x, y } = p;
  for (let i = 0; i < k; i++) [x, y] = [-y, x];
  return { x, y };
};
const turnWall = (k: number, w: Wall): Wall => {
  const a = turn(k, { x: w[0], y: w[1] });
  const b = turn(k, { x: w[2], y: w[3] });
  return [a.x, a.y, b.x, b.y];
};

const BLOCKED = 0.15 + 0.05;
const TIGHT = 0.15 + 0.035;

describe('shortestPath: lengths against the geometry', () => {
  it('a straight line across an empty room, from the start to the goal exactly', () => {
    const r = shortestPath(scene(room(-5, -5, 5, 5), { x: 0, y: 0 }, { x: 3, y: 0 }));
    expect(lengthOf(r)).toBeCloseTo(3, 6);
    if (!r.ok) return;
    expect(r.path[0]).toEqual({ x: 0, y: 0 });
    expect(r.path[r.path.length - 1]).toEqual({ x: 3, y: 0 });
    expect(r.costMap.options.blockedRadius).toBeCloseTo(BLOCKED, 9);
  });

  it('round one wall end: tangents and an arc of the body radius + margin, within the grid’s few per cent', () => {
    const r = shortestPath(scene([...room(-5, -5, 5, 5), [2, -5, 2, 0.5]], { x: 0, y: 0 }, { x: 4, y: 0 }));
    const expected = roundEnd({ x: 0, y: 0 }, { x: 4, y: 0 }, { x: 2, y: 0.5 }, BLOCKED);
    expect(lengthOf(r) / expected).toBeGreaterThan(0.99);
    expect(lengthOf(r) / expected).toBeLessThan(1.03);
  });

  const door = (gap: number): Wall[] => [...room(-1, -1.5, 5, 1.5), [2, -1.5, 2, -gap / 2], [2, gap / 2, 2, 1.5]];

  it('a 1 m door: straight through it with the comfortable margin', () => {
    const r = shortestPath(scene(door(1), { x: 0, y: 0 }, { x: 4, y: 0 }));
    expect(lengthOf(r)).toBeCloseTo(4, 6);
    expect(r.costMap.options.blockedRadius).toBeCloseTo(BLOCKED, 9);
  });

  it('a door only the tight margin fits through: straight through it, with the tight margin', () => {
    // Margin 0.2 m: a disc of 0.35 m does not pass 0.6 m; tight 0.05 m: one of 0.2 m does.
    const r = shortestPath(scene(door(0.6), { x: 0, y: 0 }, { x: 4, y: 0 }), { margin: 0.2, tightMargin: 0.05 });
    expect(lengthOf(r)).toBeCloseTo(4, 6);
    expect(r.costMap.options.blockedRadius).toBeCloseTo(0.2, 9);
  });

  it('a door too narrow for either margin: no path, after trying the tight one', () => {
    const r = shortestPath(scene(door(0.3), { x: 0, y: 0 }, { x: 4, y: 0 }));
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.code).toBe('no-path');
    expect(r.costMap.options.blockedRadius).toBeCloseTo(TIGHT, 9);
  });

  it('the scene’s robot radius is the disc’s, and an option’s robot overrides it', () => {
    const s = scene(room(-5, -5, 5, 5), { x: 0, y: 0 }, { x: 3, y: 0 }, 0.3);
    expect(shortestPath(s).costMap.options.blockedRadius).toBeCloseTo(0.3 + 0.05, 9);
    const r = shortestPath(s, { robot: { ...s.robot, bodyRadius: 0.1 }, margin: 0.02 });
    expect(r.costMap.options.blockedRadius).toBeCloseTo(0.12, 9);
    expect(lengthOf(r)).toBeCloseTo(3, 6);
  });

  it('a wider robot takes the wall end with a wider arc', () => {
    const walls: Wall[] = [...room(-5, -5, 5, 5), [2, -5, 2, 0.5]];
    const r = shortestPath(scene(walls, { x: 0, y: 0 }, { x: 4, y: 0 }, 0.45));
    const expected = roundEnd({ x: 0, y: 0 }, { x: 4, y: 0 }, { x: 2, y: 0.5 }, 0.5);
    expect(lengthOf(r) / expected).toBeGreaterThan(0.99);
    expect(lengthOf(r) / expected).toBeLessThan(1.03);
  });
});

describe('shortestPath: the window around start and goal', () => {
  it('an empty room 10 m wide: only a few metres round the segment are searched', () => {
    const r = shortestPath(scene(room(-5, -5, 5, 5), { x: 0, y: 0 }, { x: 3, y: 0 }));
    const b = gridBox(r);
    expect(b.minY).toBeGreaterThan(-2.5);
    expect(b.maxY).toBeLessThan(2.5);
    expect(b.minX).toBeGreaterThan(-2.5);
    expect(b.maxX).toBeLessThan(5.5);
  });

  it('a clear straight line is found in its first window: 1 m + twice the clearance round start and goal, no more', () => {
    const r = shortestPath(scene(room(-10, -10, 10, 10), { x: 0, y: 0 }, { x: 3, y: 0 }));
    expect(lengthOf(r)).toBeCloseTo(3, 6);
    // The window (1.4 m round the segment), the walls' reach past it (0.3 m), the planner's 0.5 m padding.
    const b = gridBox(r);
    for (const [got, want] of [[b.minX, -2.2], [b.minY, -2.2], [b.maxX, 5.2], [b.maxY, 2.2]] as const) expect(Math.abs(got - want)).toBeLessThan(0.06);
  });

  it.each([0, 1, 2, 3])('a wall 0.12 m outside the first window (turned %i quarters) still blocks the window’s cells within the clearance of it', (k) => {
    // The first window spans y ∈ [−1.4, 1.4]; the wall runs along y = 1.52, so cells of the window's top row are 0.15 m from it.
    const walls = [...room(-10, -10, 10, 10), [-1, 1.52, 4, 1.52] as Wall].map((w) => turnWall(k, w));
    const r = shortestPath(scene(walls, turn(k, { x: 0, y: 0 }), turn(k, { x: 3, y: 0 })));
    expect(lengthOf(r)).toBeCloseTo(3, 6);
    const g = r.costMap.grid;
    const costAt = (p: Point2): number => r.costMap.cost[Math.floor((p.y - g.originY) / g.resolution) * g.width + Math.floor((p.x - g.originX) / g.resolution)]!;
    expect(costAt(turn(k, { x: 1.5, y: 1.37 }))).toBe(Infinity);
    // …and the window's cells further than the clearance from every wall stay open.
    expect(Number.isFinite(costAt(turn(k, { x: 1.5, y: 1.2 })))).toBe(true);
  });

  it.each([0, 1, 2, 3])('a wall end 3 m off the segment (turned %i quarters): the window grows round the detour', (k) => {
    const walls = [...room(-10, -10, 10, 10), [2, -10, 2, 3] as Wall].map((w) => turnWall(k, w));
    const start = turn(k, { x: 0, y: 0 });
    const goal = turn(k, { x: 4, y: 0 });
    const r = shortestPath(scene(walls, start, goal));
    const expected = roundEnd(start, goal, turn(k, { x: 2, y: 3 }), BLOCKED);
    // A window stopped too early clips the wall and lets the path round its clipped end.
    expect(lengthOf(r) / expected).toBeGreaterThan(0.99);
    expect(lengthOf(r) / expected).toBeLessThan(1.05);
    // The window holds every point no further than the path from start and goal together.
    const half = lengthOf(r) / 2;
    const minor = Math.sqrt(half * half - 4);
    const b = gridBox(r);
    const e = [turn(k, { x: 2 - half, y: -minor }), turn(k, { x: 2 + half, y: minor })];
    expect(b.minX).toBeLessThan(Math.min(e[0]!.x, e[1]!.x));
    expect(b.maxX).toBeGreaterThan(Math.max(e[0]!.x, e[1]!.x));
    expect(b.minY).toBeLessThan(Math.min(e[0]!.y, e[1]!.y));
    expect(b.maxY).toBeGreaterThan(Math.max(e[0]!.y, e[1]!.y));
    // …and grows with the detour, not to the whole 20 m room across the segment.
    expect(k % 2 === 0 ? b.maxY - b.minY : b.maxX - b.minX).toBeLessThan(14);
  });

  it.each([0, 1, 2, 3])('a wall across the whole first window (turned %i quarters): the way round its clipped end, through the padding, is too long to stop at, so it grows', (k) => {
    const walls = [...room(-10, -10, 10, 10), [2, -10, 2, 8] as Wall].map((w) => turnWall(k, w));
    const start = turn(k, { x: 0, y: 0 });
    const goal = turn(k, { x: 4, y: 0 });
    const r = shortestPath(scene(walls, start, goal));
    const expected = roundEnd(start, goal, turn(k, { x: 2, y: 8 }), BLOCKED);
    expect(lengthOf(r) / expected).toBeGreaterThan(0.99);
    expect(lengthOf(r) / expected).toBeLessThan(1.05);
  });

  it('a robot 1 m wide: no path in the first window, even round its padding, so the window grows and finds one', () => {
    // Blocked within 0.55 m: the planner's 0.5 m ring of unknown cells round the window is cut
    // where the wall leaves the window, so the first window has no path at all.
    const walls = [...room(-10, -10, 10, 10), [2, -10, 2, 6] as Wall];
    const r = shortestPath(scene(walls, { x: 0, y: 0 }, { x: 4, y: 0 }, 0.5));
    const expected = roundEnd({ x: 0, y: 0 }, { x: 4, y: 0 }, { x: 2, y: 6 }, 0.55);
    expect(lengthOf(r) / expected).toBeGreaterThan(0.99);
    expect(lengthOf(r) / expected).toBeLessThan(1.05);
  });

  it('a wall given end first and a diagonal goal: still round its far end', () => {
    const r = shortestPath(scene([...room(-10, -10, 10, 10), [2, 3, 2, -10]], { x: 0, y: 0 }, { x: 4, y: -1 }));
    const expected = roundEnd({ x: 0, y: 0 }, { x: 4, y: -1 }, { x: 2, y: 3 }, BLOCKED);
    expect(lengthOf(r) / expected).toBeGreaterThan(0.99);
    expect(lengthOf(r) / expected).toBeLessThan(1.05);
  });

  const cage = [...room(-20, -20, 20, 20), ...room(9, 9, 11, 11)];

  it('an enclosed goal in a 40 m room: unreachable, known from a window round its enclosure', () => {
    const r = shortestPath(scene(cage, { x: 0, y: 0 }, { x: 10, y: 10 }));
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.code).toBe('no-path');
    const b = gridBox(r);
    expect(b.maxX - b.minX).toBeLessThan(20);
    expect(b.maxY - b.minY).toBeLessThan(20);
  });

  it('an enclosed start: unreachable goal, known as soon', () => {
    const r = shortestPath(scene(cage, { x: 10, y: 10 }, { x: 0, y: 0 }));
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.code).toBe('no-path');
    const b = gridBox(r);
    expect(b.maxX - b.minX).toBeLessThan(20);
  });

  it('a start within its closed cage’s inflated band: still unreachable', () => {
    const r = shortestPath(scene([...room(-20, -20, 20, 20), ...room(9, 9, 11, 11)], { x: 9.1, y: 10 }, { x: 12, y: 10 }));
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.code).toBe('no-path');
  });

  it('a start inside a wall’s inflated band: round the wall’s end, never through it', () => {
    // 0.1 m from a wall (blocked within 0.2 m) that hangs from y = −5 to 0.5 between start and goal.
    const walls: Wall[] = [...room(-5, -5, 5, 5), [2, -5, 2, 0.5]];
    const r = shortestPath(scene(walls, { x: 1.9, y: 0 }, { x: 4, y: 0 }));
    const L = lengthOf(r);
    expect(L).toBeGreaterThan(roundEnd({ x: 1.9, y: 0 }, { x: 4, y: 0 }, { x: 2, y: 0.5 }, BLOCKED) - 0.15);
    if (r.ok) for (const p of r.path) expect(p.y > 0.5 || Math.abs(p.x - 2) > 0.05).toBe(true);
    // The same from far enough out to start free: the path from inside is no shorter than that one less the step out.
    expect(L).toBeGreaterThan(lengthOf(shortestPath(scene(walls, { x: 1.7, y: 0 }, { x: 4, y: 0 }))) - 0.25);
  });

  it('a start inside a closed cage, its goal far outside: unreachable, not a line through the cage', () => {
    const r = shortestPath(scene([...room(-20, -20, 20, 20), ...room(9, 9, 11, 11)], { x: 9.1, y: 10 }, { x: 0, y: 0 }));
    expect(r.ok).toBe(false);
  });

  it('a goal on a wall: goal-blocked at once, with the comfortable margin, from the first window', () => {
    const r = shortestPath(scene([...room(-20, -20, 20, 20), [5, -1, 5, 1]], { x: 0, y: 0 }, { x: 5, y: 0 }));
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.code).toBe('goal-blocked');
    expect(r.costMap.options.blockedRadius).toBeCloseTo(BLOCKED, 9);
    const b = gridBox(r);
    expect(b.maxX - b.minX).toBeLessThan(12);
  });
});

describe('shortestPath: coarse cells and the cell budget', () => {
  it('a 75 m diagonal in open space: cells just coarser than 5 cm, about the budget of them, the straight line', () => {
    const r = shortestPath(scene([], { x: 0, y: 0 }, { x: 75, y: 75 }));
    expect(lengthOf(r)).toBeCloseTo(75 * Math.SQRT2, 6);
    const g = r.costMap.grid;
    // 76 m a side with the padding: (76 m)² / 2 000 000 cells → 5.4 cm.
    expect(g.resolution).toBeGreaterThan(0.053);
    expect(g.resolution).toBeLessThan(0.056);
    expect(g.width * g.height).toBeLessThan(1.1 * MAX_SHORTEST_CELLS);
    expect(g.width * g.height).toBeGreaterThan(0.9 * MAX_SHORTEST_CELLS);
    // The budget is for the walls' raster: the window (76 m a side) and the walls' reach past it
    // (0.2 m + two cells), the planner's padding of 0.5 m a side coming on top.
    const side = (n: number): number => n * g.resolution - 2 * 0.5;
    const raster = (side(g.width) * side(g.height)) / g.resolution ** 2;
    expect(raster).toBeLessThan(1.004 * MAX_SHORTEST_CELLS);
    expect(raster).toBeGreaterThan(0.996 * MAX_SHORTEST_CELLS);
  });

  it('a 300 m diagonal: not computed, and the message says the window and the budget', () => {
    const r = shortestPath(scene([], { x: 0, y: 0 }, { x: 300, y: 300 }));
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.code).toBe('no-path');
    // The box of start and goal padded by 0.5 m a side.
    expect(r.reason).toBe(`the reference path was not computed: its search window grew to 301 m × 301 m, more than ${MAX_SHORTEST_CELLS} cells of ${MAX_SHORTEST_RESOLUTION} m`);
    expect(r.costMap.grid.width * r.costMap.grid.height).toBe(0);
    expect(r.costMap.grid.originX).toBeCloseTo(-0.5, 9);
  });

  it.each([0.1, 0.3])('a cell of %f m asked for is the cell searched (even coarser than the budget’s)', (res) => {
    const r = shortestPath(scene(room(-5, -5, 5, 5), { x: 0, y: 0 }, { x: 3, y: 0 }), { resolution: res });
    expect(r.costMap.grid.resolution).toBe(res);
    expect(lengthOf(r)).toBeCloseTo(3, 6);
  });
});

describe('shortestPath: start and goal; mapFrameOf', () => {
  it('start and goal given: the path joins them, not the scene’s', () => {
    const s = scene(room(-5, -5, 5, 5), { x: 0, y: 0 }, { x: 3, y: 0 });
    const start: Pose2 = { x: -2, y: 1, theta: 1 };
    const r = shortestPath(s, {}, start, { x: 2, y: -2 });
    expect(lengthOf(r)).toBeCloseTo(5, 6);
    if (!r.ok) return;
    expect(r.path[0]).toEqual({ x: -2, y: 1 });
    expect(r.path[r.path.length - 1]).toEqual({ x: 2, y: -2 });
    const only = shortestPath(s, {}, start);
    expect(lengthOf(only)).toBeCloseTo(Math.hypot(5, 1), 6);
  });

  it('the map frame puts the start pose at the origin, heading along +x', () => {
    const s = makeScene({ walls: [], start: { x: 1, y: 2, theta: Math.PI / 2 }, goal: { x: 1, y: 5 } });
    const m = mapFrameOf(s);
    const origin = compose(m, s.start);
    expect(origin.x).toBeCloseTo(0, 9);
    expect(origin.y).toBeCloseTo(0, 9);
    expect(origin.theta).toBeCloseTo(0, 9);
    expect(m.theta).toBeCloseTo(-Math.PI / 2, 9);
    // The goal 3 m ahead of the start's heading.
    const g = transformPoint(m, s.goal);
    expect(g.x).toBeCloseTo(3, 9);
    expect(g.y).toBeCloseTo(0, 9);
  });
});

describe('shortestPath: walls that make the scene, straight lines every way', () => {
  it.each([
    ['start to end', [2, -10, 2, 3]],
    ['end to start', [2, 3, 2, -10]],
  ] as [string, Wall][])('a lone wall, given %s, and no room: round its near end', (_, w) => {
    const r = shortestPath(scene([w], { x: 0, y: 0 }, { x: 4, y: 0 }));
    const expected = roundEnd({ x: 0, y: 0 }, { x: 4, y: 0 }, { x: 2, y: 3 }, BLOCKED);
    expect(lengthOf(r) / expected).toBeGreaterThan(0.99);
    expect(lengthOf(r) / expected).toBeLessThan(1.05);
  });

  it.each([
    { x: 3, y: 1 },
    { x: -1, y: 3 },
    { x: -3, y: -1 },
    { x: 1, y: -3 },
  ])('a straight line to (%o): its length, within a few metres of the segment', (goal) => {
    const r = shortestPath(scene(room(-5, -5, 5, 5), { x: 0, y: 0 }, goal));
    expect(lengthOf(r)).toBeCloseTo(Math.sqrt(10), 6);
    const b = gridBox(r);
    expect(b.minX).toBeGreaterThan(Math.min(0, goal.x) - 2.5);
    expect(b.maxX).toBeLessThan(Math.max(0, goal.x) + 2.5);
    expect(b.minY).toBeGreaterThan(Math.min(0, goal.y) - 2.5);
    expect(b.maxY).toBeLessThan(Math.max(0, goal.y) + 2.5);
  });

  it('a robot 2 cm wide cannot slip through a wall between its raster’s samples', () => {
    const s = scene([...room(-5, -5, 5, 5), [2, -5, 2, 0.5]], { x: 0, y: 0 }, { x: 4, y: 0 }, 0.02);
    const r = shortestPath(s, { margin: 0.01, tightMargin: 0.005 });
    const expected = roundEnd({ x: 0, y: 0 }, { x: 4, y: 0 }, { x: 2, y: 0.5 }, 0.03);
    expect(lengthOf(r) / expected).toBeGreaterThan(0.99);
    expect(lengthOf(r) / expected).toBeLessThan(1.05);
  });
});
