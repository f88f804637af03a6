/**
 * planPath as its callers see it: the path that comes back for a map, a start and a goal.
 * Hand-made maps on 0.1 m cells (0.05 m for the scans) whose expected answers follow from the
 * inputs: with a blocked radius of 0.25 m, a cell is open when its centre lies at least three
 * cells (0.3 m) from every occupied cell's centre, two cells (0.2 m) is blocked. Covers the
 * shortcut to a straight segment, a start or goal in the inflated band, on a wall, off the map
 * or in the map's corner cell, a goal beyond the planning grid's cell budget (the waypoint at
 * the window's edge, and the reasons when there is none), corners a robot narrower than a cell
 * may not cut, and obstacles seen only by the latest scan.
 */
import { describe, expect, it } from 'vitest';
import type { Point2 } from '../../src/core/pose.js';
import type { OccupancyGrid, Scan } from '../../src/core/types.js';
import type { PlacedScan } from '../../src/planner/evidence.js';
import { planPath, type PlanQuery, type PlanResult } from '../../src/planner/plan-path.js';
import { cellIndex } from '../../src/planner/planning-grid.js';
import { pathSamples } from './path-samples.js';
import { boxGrid, gridFromAscii } from './grids.js';

const inflation = { blockedRadius: 0.25, costRadius: 0.5, proximityWeight: 2, unknownPenalty: 0.3 };
const gridOpts = { resolution: 0.1, occupiedThreshold: 65, freeThreshold: 20, padding: 0 };
const query: PlanQuery = { inflation, grid: gridOpts, preferredClearance: 0.35, goalSlack: 0.15 };
const withGrid = (grid: Partial<PlanQuery['grid']>, q: Partial<PlanQuery> = {}): PlanQuery => ({ ...query, ...q, grid: { ...gridOpts, ...grid } });

type Found = Extract<PlanResult, { ok: true }>;
type Failed = Extract<PlanResult, { ok: false }>;

/** A w × h-cell map of `res` cells with its lower-left corner at (ox, oy): free, except where `occupied(cx, cy)`. */
function cellMap(w: number, h: number, res: number, occupied: (cx: number, cy: number) => boolean = () => false, ox = 0, oy = 0): OccupancyGrid {
  const data = new Int8Array(w * h);
  for (let cy = 0; cy < h; cy++) for (let cx = 0; cx < w; cx++) if (occupied(cx, cy)) data[cy * w + cx] = 100;
  return { resolution: res, originX: ox, originY: oy, width: w, height: h, data };
}

function found(r: PlanResult): Found {
  if (!r.ok) throw new Error(`expected a path, got ${r.code}: ${r.reason}`);
  return r;
}

function failed(r: PlanResult): Failed {
  if (r.ok) throw new Error(`expected no path, got one of ${r.path.length} points`);
  return r;
}

/**
 * What holds for every path: it starts exactly at the robot, in the robot's cell; its cells are
 * a chain of 8-neighbours (no cell twice in a row, none skipped); every vertex but the two ends
 * is the centre of one of them; lengthM is the polyline's length.
 */
function expectWellFormed(r: Found, start: Point2): void {
  const g = r.costMap.grid;
  const W = g.width;
  expect(r.path[0]).toEqual(start);
  expect(r.cells[0]).toBe(cellIndex(g, start));
  for (let k = 1; k < r.cells.length; k++) {
    const a = r.cells[k - 1]!;
    const b = r.cells[k]!;
    expect(Math.max(Math.abs((a % W) - (b % W)), Math.abs(Math.floor(a / W) - Math.floor(b / W))), `cells ${k - 1} → ${k}`).toBe(1);
  }
  const centres = new Set(r.cells.map((c) => `${(g.originX + ((c % W) + 0.5) * g.resolution).toFixed(6)},${(g.originY + (Math.floor(c / W) + 0.5) * g.resolution).toFixed(6)}`));
  for (const p of r.path.slice(1, -1)) expect(centres.has(`${p.x.toFixed(6)},${p.y.toFixed(6)}`)).toBe(true);
  let L = 0;
  for (let k = 1; k < r.path.length; k++) L += Math.hypot(r.path[k]!.x - r.path[k - 1]!.x, r.path[k]!.y - r.path[k - 1]!.y);
  expect(r.lengthM).toBeCloseTo(L, 9);
}

const column = (r: Found, c: number): number => c % r.costMap.grid.width;
const row = (r: Found, c: number): number => Math.floor(c / r.costMap.grid.width);

describe('planPath: the path to a goal in open space', () => {
  it('is the straight segment from the robot to the goal when nothing is near it (the shortcut step)', () => {
    // A 4 × 3 m room; both ends and the line between them lie over 0.5 m from the walls (out of the cost band).
    const start = { x: 0.83, y: 0.71 };
    const goal = { x: 3.12, y: 2.24 };
    const r = found(planPath(boxGrid(4, 3, 0.1), start, goal, query));
    expectWellFormed(r, start);
    expect(r.path).toEqual([start, goal]);
    expect(r.lengthM).toBeCloseTo(Math.hypot(3.12 - 0.83, 2.24 - 0.71), 9);
    expect(r.cells[r.cells.length - 1]).toBe(cellIndex(r.costMap.grid, goal));
    expect(r.goalMovedM).toBe(0);
    expect(r.towardGoal).toBe(false);
  });

  it('ends exactly at a goal in the corner cell of the map (cell 0 of the grid), not at a waypoint toward it', () => {
    // A free 2 × 1 m patch, no padding: the planning grid is the map, and (0.02, 0.03) lies in its cell 0.
    const start = { x: 1.55, y: 0.55 };
    const goal = { x: 0.02, y: 0.03 };
    const r = found(planPath(cellMap(20, 10, 0.1), start, goal, query));
    expect(cellIndex(r.costMap.grid, goal)).toBe(0);
    expectWellFormed(r, start);
    expect(r.path).toEqual([start, goal]);
    expect(r.towardGoal).toBe(false);
    expect(r.goalMovedM).toBe(0);
  });

  it('reaches a start and a goal off the map through the unknown padding, exactly, in a straight line', () => {
    // The known map is a free 2 × 2 m patch; start and goal lie a metre and two off it either side.
    const start = { x: -0.95, y: 1.05 };
    const goal = { x: 4.05, y: 1.05 };
    const r = found(planPath(cellMap(20, 20, 0.1), start, goal, withGrid({ padding: 0.5 })));
    expectWellFormed(r, start);
    expect(r.path[r.path.length - 1]).toEqual(goal);
    // Straight along y = 1.05 (the shortcut may keep a vertex on the line where free meets unknown).
    for (const p of r.path) expect(p.y).toBeCloseTo(1.05, 9);
    expect(r.lengthM).toBeCloseTo(5, 9);
    expect(r.towardGoal).toBe(false);
  });
});

describe('planPath: start and goal that are not ordinary', () => {
  it('starts at the robot and ends at the goal when both lie in one cell', () => {
    const start = { x: 1.51, y: 1.51 };
    const goal = { x: 1.59, y: 1.58 };
    const r = found(planPath(boxGrid(3, 3, 0.1), start, goal, query));
    expect(r.path).toEqual([start, goal]);
    expect(r.lengthM).toBeCloseTo(Math.hypot(0.08, 0.07), 9);
  });

  it('a goal or a start that is not a finite point is refused as such, not blamed on the robot', () => {
    const room = boxGrid(3, 3, 0.1);
    const q = withGrid({ padding: 0.5 });
    const g = planPath(room, { x: 1.5, y: 1.5 }, { x: NaN, y: 1 }, q) as Failed;
    expect(g.ok).toBe(false);
    expect(g.code).toBe('goal-blocked');
    expect(g.reason).toBe('the goal (NaN, 1) is not a point on the map');
    // The cost map still covers the known map, around the robot.
    expect(g.costMap.grid.width * g.costMap.grid.height).toBeGreaterThan(30 * 30);
    const s = planPath(room, { x: 1.5, y: Infinity }, { x: 1, y: 1 }, q) as Failed;
    expect(s.code).toBe('start-blocked');
    expect(s.reason).toBe('the start (1.5, Infinity) is not a point on the map');
  });
});

describe('planPath: a start inside the inflated band or boxed in', () => {
  // A 3 × 3 m room, walls one cell thick (cell centres at 0.05 and 2.95).
  const room = boxGrid(3, 3, 0.1);

  it('steps a robot in the corner band out by the fewest cells, diagonally, then plans on open cells', () => {
    // (0.15, 0.15) is cell (1, 1), 0.1 m from both walls. The first open cell is (3, 3), two diagonal steps away.
    const start = { x: 0.15, y: 0.15 };
    const goal = { x: 2.05, y: 2.05 };
    const r = found(planPath(room, start, goal, query));
    expectWellFormed(r, start);
    expect(r.cells.slice(0, 3).map((c) => [column(r, c), row(r, c)])).toEqual([
      [1, 1],
      [2, 2],
      [3, 3],
    ]);
    for (const c of r.cells.slice(2)) expect(Number.isFinite(r.costMap.cost[c]!)).toBe(true);
    expect(r.path[r.path.length - 1]).toEqual(goal);
  });

  it('steps a robot localized onto a wall cell out to the first open column, three cells in', () => {
    const start = { x: 0.05, y: 1.55 };
    const goal = { x: 2.05, y: 1.55 };
    const r = found(planPath(room, start, goal, query));
    expectWellFormed(r, start);
    expect(r.cells.slice(0, 4).map((c) => column(r, c))).toEqual([0, 1, 2, 3]);
    for (const c of r.cells.slice(3)) expect(Number.isFinite(r.costMap.cost[c]!)).toBe(true);
    expect(r.path[r.path.length - 1]).toEqual(goal);
  });

  it('says the robot is boxed in when it stands in a closet narrower than its diameter, even with open space just behind the closet wall', () => {
    // A closet of 3 × 3 free cells (10..12) walled by cells 9 and 13 in the 3 × 3 m room: its best cell,
    // the middle, is 0.2 m from the walls. Open cells lie three cells beyond the closet wall (five steps
    // from the middle), but the robot cannot step out through the wall.
    const closet = cellMap(30, 30, 0.1, (cx, cy) => cx === 0 || cy === 0 || cx === 29 || cy === 29 || (cx >= 9 && cx <= 13 && cy >= 9 && cy <= 13 && (cx === 9 || cx === 13 || cy === 9 || cy === 13)));
    const r = failed(planPath(closet, { x: 1.15, y: 1.15 }, { x: 2.45, y: 2.45 }, query));
    expect(r.code).toBe('start-blocked');
    expect(r.reason).toBe('the robot at (1.15, 1.15) is boxed in by obstacles closer than its radius');
    expect(r.expanded).toBe(0);
  });
});

describe('planPath: a goal inside the inflated band or on an obstacle', () => {
  const room = boxGrid(3, 3, 0.1);
  const start = { x: 1.55, y: 1.55 };

  it('moves a goal in the corner band to the nearest open cell and says by how much', () => {
    // The goal's cell (1, 1) is blocked; within goalSlack (two steps) the only open cell is (3, 3).
    const goal = { x: 0.15, y: 0.15 };
    const r = found(planPath(room, start, goal, query));
    expectWellFormed(r, start);
    const end = r.path[r.path.length - 1]!;
    expect(end.x).toBeCloseTo(0.35, 9);
    expect(end.y).toBeCloseTo(0.35, 9);
    expect(r.goalMovedM).toBeCloseTo(Math.hypot(0.2, 0.2), 6);
    expect(r.towardGoal).toBe(false);
    // Measured from the goal itself, not its cell's centre: from (0.11, 0.11) the same end is 0.34 m away.
    const off = found(planPath(room, start, { x: 0.11, y: 0.11 }, query));
    expect(off.path[off.path.length - 1]).toEqual(end);
    expect(off.goalMovedM).toBeCloseTo(Math.hypot(0.24, 0.24), 6);
  });

  it('gives up on a goal in the band with no open cell within goalSlack, saying it is too close to an obstacle', () => {
    // goalSlack 0.05 m: one step, and every neighbour of cell (1, 1) is blocked too.
    const r = failed(planPath(room, start, { x: 0.15, y: 0.15 }, { ...query, goalSlack: 0.05 }));
    expect(r.code).toBe('goal-blocked');
    expect(r.reason).toBe('the goal (0.15, 0.15) is closer than 0.25 m to an obstacle');
    expect(r.expanded).toBe(0);
  });

  it('gives up on a goal on a wall cell whose nearest open cell is beyond goalSlack, saying it lies on an obstacle', () => {
    // The wall cell (0, 15): the first open column is three steps in, goalSlack allows two.
    const r = failed(planPath(room, start, { x: 0.05, y: 1.55 }, query));
    expect(r.code).toBe('goal-blocked');
    expect(r.reason).toBe('the goal (0.05, 1.55) lies on an obstacle');
  });
});

describe('planPath: corners', () => {
  it('treats a diagonal line of single occupied cells as a wall when the blocked radius is under a cell', () => {
    // Occupied cells (i, i): every free cell has 0.1 m of clearance, open at a 0.05 m radius, but the only
    // way across is diagonally between two occupied cells, which is not safe for a robot narrower than a cell.
    const g = gridFromAscii(['....#', '...#.', '..#..', '.#...', '#....'], 0.1);
    const q = { ...query, inflation: { ...inflation, blockedRadius: 0.05, costRadius: 0.05 } };
    const r = failed(planPath(g, { x: 0.45, y: 0.05 }, { x: 0.05, y: 0.45 }, q));
    expect(r.code).toBe('no-path');
    // The ten cells below the diagonal, all searched.
    expect(r.reason).toBe('no path through free or unknown space from (0.45, 0.05) to the goal (0.05, 0.45) (searched 10 cells of 0.1 m)');
    expect(r.expanded).toBe(10);
  });
});

describe('planPath: the latest scans', () => {
  /** A scan from (1, 1.5) facing +x, one beam a degree over ±90°, of a board the map does not have: x = 2, y ∈ [1, 2]. */
  function boardScan(): { placed: PlacedScan[]; points: Point2[] } {
    const n = 181;
    const ranges = new Float32Array(n).fill(NaN);
    const points: Point2[] = [];
    for (let k = 0; k < n; k++) {
      const a = ((k - 90) * Math.PI) / 180;
      if (Math.abs(Math.tan(a)) > 0.5) continue;
      ranges[k] = 1 / Math.cos(a);
      points.push({ x: 1 + ranges[k]! * Math.cos(a), y: 1.5 + ranges[k]! * Math.sin(a) });
    }
    const scan: Scan = { stamp: 0, angleMin: -Math.PI / 2, angleIncrement: Math.PI / 180, rangeMin: 0.05, rangeMax: 6, ranges };
    return { placed: [{ pose: { x: 1, y: 1.5, theta: 0 }, scan }], points };
  }

  it('goes around an obstacle only the scan has seen, keeping the blocked radius from its returns', () => {
    const map = boxGrid(4, 3, 0.05);
    const start = { x: 1, y: 1.5 };
    const goal = { x: 3, y: 1.5 };
    const q = withGrid({ resolution: 0.05 });
    // Without the scan: straight across the room.
    expect(found(planPath(map, start, goal, q)).lengthM).toBeCloseTo(2, 9);
    const { placed, points } = boardScan();
    const r = found(planPath(map, start, goal, q, placed));
    expectWellFormed(r, start);
    expect(r.path[r.path.length - 1]).toEqual(goal);
    // Everywhere along the path: at least the blocked radius from every return, less a 0.05 m cell.
    let nearest = Infinity;
    for (const s of pathSamples(r.path, 0.01)) for (const p of points) nearest = Math.min(nearest, Math.hypot(s.x - p.x, s.y - p.y));
    expect(nearest).toBeGreaterThan(0.25 - 0.05);
    // It crosses x = 2 at least 0.2 m beyond the outermost return (|y − 1.5| ≤ tan 26° there): by the
    // triangle inequality no shorter than the two straight legs to that crossing.
    const reach = Math.max(...points.map((p) => Math.abs(p.y - 1.5)));
    expect(reach).toBeCloseTo(Math.tan((26 * Math.PI) / 180), 6);
    expect(r.lengthM).toBeGreaterThan(2 * Math.hypot(1, reach + 0.2));
    expect(r.lengthM).toBeLessThan(2 * Math.hypot(1, 0.5 + 0.35) * 1.1);
  });
});

describe('planPath: a goal beyond the planning grid\'s cell budget', () => {
  it('ends at the window\'s corner cell nearest a goal far to the lower left, and says it only went toward it', () => {
    // A free 2 × 2 m patch at (0, 0); the goal 40 m and 30 m off. The grid covers the patch and
    // BEYOND_MAP_M (10 m) toward the goal, plus 0.5 m padding: [-10.5, 2.5]², 130 × 130 cells,
    // within 17 000. The waypoint is the centre of its cell (0, 0), straight down the diagonal.
    const start = { x: 1.05, y: 1.05 };
    const goal = { x: -40.05, y: -30.05 };
    const r = found(planPath(cellMap(20, 20, 0.1), start, goal, withGrid({ padding: 0.5, maxCells: 17_000 })));
    expect(r.costMap.grid.width).toBe(130);
    expect(r.costMap.grid.height).toBe(130);
    expectWellFormed(r, start);
    expect(r.towardGoal).toBe(true);
    const end = r.path[r.path.length - 1]!;
    expect(end.x).toBeCloseTo(-10.45, 9);
    expect(end.y).toBeCloseTo(-10.45, 9);
    // Straight down the diagonal: as long as the distance to the waypoint.
    expect(r.lengthM).toBeCloseTo(11.5 * Math.SQRT2, 6);
  });

  it('says so, with the window and the goal, when the robot is shut in a room and the goal lies beyond the budget', () => {
    // A closed 2 × 2 m room at (0, 10); the goal 41 m to the west. The grid: x ∈ [-10.5, 2.5],
    // y ∈ [9.5, 12.5] (13 m × 3 m, 3900 cells ≤ 4000). Inside the room the open cells are 3..16
    // in both directions (0.3 m from the wall centres): 196, all searched.
    const room = { ...boxGrid(2, 2, 0.1), originY: 10 };
    const r = failed(planPath(room, { x: 1.05, y: 11.05 }, { x: -40.05, y: 11.05 }, withGrid({ padding: 0.5, maxCells: 4000 })));
    expect(r.code).toBe('no-path');
    expect(r.reason).toBe(
      'no path through free or unknown space from (1.05, 11.05) within the 13 m × 3 m planning window toward the goal (-40.05, 11.05), 41 m away (searched 196 cells of 0.1 m)',
    );
    expect(r.expanded).toBe(196);
  });

  describe('when the window\'s edge toward the goal falls inside a mapped obstacle', () => {
    // A 60 × 4 m strip at (0, 0), solid from x = 20 to 32 across its whole width, free elsewhere;
    // 0.15 m padding (the padding cells beside the solid part are blocked too). The goal lies
    // 86 m and more to the west: the grid is cropped to a 20 m × 4.3 m window (8600 cells' area)
    // around the robot, whose west edge lies in the solid part. The open cells nearest to it (in
    // steps) are the padding cells at x = 32.15 diagonally off the solid part's corners (31.95, 0.05)
    // and (31.95, 3.95): (32.15, -0.15) and (32.15, 4.15), 0.28 m from them; inside the strip the
    // first open column is x = 32.25, a step farther.
    const strip = cellMap(600, 40, 0.1, (cx) => cx >= 200 && cx < 320);
    const goal = { x: -50.05, y: 2.05 };
    const q = withGrid({ padding: 0.15, maxCells: 8600 }, { goalSlack: 0.15 });

    it('ends at the nearest open cell to the edge waypoint, 3.1 m in, well beyond goalSlack', () => {
      // Robot at x = 39.05: the window is x ∈ [29, 49.1], its west edge cell (29.05, 2.05).
      const start = { x: 39.05, y: 2.05 };
      const r = found(planPath(strip, start, goal, q));
      expect(r.costMap.grid.originX).toBeCloseTo(29, 9);
      expectWellFormed(r, start);
      expect(r.towardGoal).toBe(true);
      const end = r.path[r.path.length - 1]!;
      expect(end.x).toBeCloseTo(32.15, 9);
      expect([-0.15, 4.15].some((y) => Math.abs(end.y - y) < 1e-9)).toBe(true);
    });

    it('says there is no open cell toward the goal when none lies within 5 m of the edge waypoint', () => {
      // Robot at x = 36.05: the window is x ∈ [26, 46.1] (201 × 44 cells), its edge cell 61 steps from x = 32.15.
      const r = failed(planPath(strip, { x: 36.05, y: 2.05 }, goal, q));
      expect(r.code).toBe('no-path');
      expect(r.reason).toBe('no open cell within the 20 m × 4 m planning window toward the goal (-50.05, 2.05), 86 m away');
      expect(r.expanded).toBe(0);
    });
  });
});
