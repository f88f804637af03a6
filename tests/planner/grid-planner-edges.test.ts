// GridPlanner seen from outside, on small hand-made maps: when it plans again and when it keeps
// its path, the speed it drives at in a narrow place, what its notes and reasons say, and its
// options at their boundaries. Every test drives `step` directly (no mission): a few plans each.
import { describe, expect, it } from 'vitest';
import type { PlannerOutput, SlamMap } from '../../src/core/contracts.js';
import { DEFAULT_ROBOT } from '../../src/core/params.js';
import type { Point2, Pose2 } from '../../src/core/pose.js';
import type { OccupancyGrid, Scan } from '../../src/core/types.js';
import { DEFAULT_GRID_PLANNER, GridPlanner } from '../../src/planner/grid.js';
import { DEFAULT_PLANNING_GRID, toPlanningGrid } from '../../src/planner/planning-grid.js';
import { boxGrid } from './grids.js';

const emptyScan: Scan = { stamp: 0, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges: new Float32Array(360).fill(NaN) };

/** A scan with one return at (x, y) in the robot frame, or several. */
function scanOf(...pts: [number, number][]): Scan {
  const ranges = new Float32Array(360).fill(NaN);
  let angleMin = 0;
  if (pts.length === 1) {
    // One beam, aimed exactly at the point.
    const [x, y] = pts[0]!;
    angleMin = Math.atan2(y, x);
    ranges[0] = Math.hypot(x, y);
  } else {
    for (const [x, y] of pts) {
      const k = Math.round((((Math.atan2(y, x) * 180) / Math.PI + 360) % 360));
      ranges[k] = Math.hypot(x, y);
    }
  }
  return { stamp: 0, angleMin, angleIncrement: Math.PI / 180, rangeMin: 0.05, rangeMax: 6, ranges };
}

/** A SLAM map whose grid and version the test changes, counting the grids fetched (one per plan). */
class TestMap implements SlamMap {
  grids = 0;
  constructor(
    public g: OccupancyGrid,
    public version = 1,
    private readonly busyMs = 0,
  ) {}
  lines(): never[] {
    return [];
  }
  grid(): OccupancyGrid {
    this.grids++;
    const t = performance.now();
    while (performance.now() - t < this.busyMs);
    return this.g;
  }
}

const pose = (x: number, y: number, theta = 0): Pose2 => ({ x, y, theta });
const step = (p: GridPlanner, map: SlamMap, at: Pose2, goal: Point2, time: number, scan: Scan = emptyScan): PlannerOutput => p.step({ pose: at, map, scan, goal, time });
const noteOf = (o: PlannerOutput): string => (o.kind === 'drive' ? (o.note ?? '') : `<${o.kind}>`);
const drive = (o: PlannerOutput) => {
  if (o.kind !== 'drive') throw new Error(`expected a drive command, got ${o.kind}`);
  return o;
};

// A 4 × 3 m room (walls one 5 cm cell thick), nothing in it.
const room = (): OccupancyGrid => boxGrid(4, 3, 0.05);
/**
 * The room split at x = 2 by a wall one cell thick, with a gap of `cells` cells around row 30
 * (y ∈ [1.5, 1.55], centre 1.525). Clearance at the gap's centre is the distance to the jamb
 * cells' centres: (cells + 1) / 2 cells for an odd count.
 */
function wallWithGap(cells: number, extraGap?: [number, number]): OccupancyGrid {
  const g = room();
  const lo = 30 - (cells - 1) / 2;
  const hi = 30 + (cells - 1) / 2;
  for (let cy = 0; cy < g.height; cy++) {
    const open = (cy >= lo && cy <= hi) || (extraGap !== undefined && cy >= extraGap[0] && cy <= extraGap[1]);
    if (!open) g.data[cy * g.width + 40] = 100;
  }
  return g;
}
const ROW30 = 1.525;

describe('GridPlanner: identity, queries and the goal tolerance', () => {
  it('is called grid, and its searches are sized from the robot and the options', () => {
    const p = new GridPlanner();
    expect(p.name).toBe('grid');
    const q = p.queries();
    // Body 0.15 + margin 0.05 = 0.2 blocked; + cost band 0.25 = 0.45; preferred = blocked + 0.6 × band = 0.35.
    expect(q.comfortable.inflation.blockedRadius).toBeCloseTo(0.2, 12);
    expect(q.comfortable.inflation.costRadius).toBeCloseTo(0.45, 12);
    expect(q.comfortable.preferredClearance).toBeCloseTo(0.35, 12);
    // Tight: 0.15 + 0.035 = 0.185; 0.435; 0.335. Goal slack: tolerance 0.1 + one 5 cm cell.
    expect(q.tight.inflation.costRadius).toBeCloseTo(0.435, 12);
    expect(q.tight.preferredClearance).toBeCloseTo(0.335, 12);
    expect(q.tight.goalSlack).toBeCloseTo(0.15, 12);
    expect(q.look).toEqual({ radius: 0.1, penalty: 4 });
  });
  it('is done at exactly goalTolerance from the goal, and drives just beyond it', () => {
    // 0.125 = 1/8 is exact in binary: 1.125 − 1 is exactly the tolerance.
    const p = new GridPlanner({ goalTolerance: 0.125 });
    const map = new TestMap(room());
    expect(step(p, map, pose(1, 1.5), { x: 1.125, y: 1.5 }, 0).kind).toBe('done');
    expect(step(p, map, pose(1, 1.5), { x: 1.25, y: 1.5 }, 0).kind).toBe('drive');
  });
});

describe('GridPlanner: the first plan and what it says', () => {
  it('plans once, names it, drives straight at a speed within the limits and keeps the path while nothing changes', () => {
    const p = new GridPlanner();
    const map = new TestMap(room());
    const goal = { x: 3, y: 1.5 };
    const out = drive(step(p, map, pose(1, 1.5), goal, 0));
    // Nothing between start and goal: the path is the 2 m straight line, comfortable, not approaching.
    expect(out.note).toMatch(/^plan #1 \(first plan\): 2\.00 m$/);
    expect(out.path![0]).toEqual({ x: 1, y: 1.5 });
    expect(out.path![out.path!.length - 1]).toEqual(goal);
    expect(out.cmd.left).toBeGreaterThan(0);
    expect(out.cmd.left).toBeCloseTo(out.cmd.right, 9);
    expect(out.cmd.left).toBeLessThanOrEqual(DEFAULT_ROBOT.maxWheelSpeed + 1e-12);
    expect(p.currentPath()).toBe(out.path);
    // Same map version, robot on the path, empty scans, goal 2 m away (not a waypoint toward a far
    // goal): no reason to plan again for two seconds.
    for (let t = 0.2; t <= 2.001; t += 0.2) {
      const o = drive(step(p, map, pose(1, 1.5), goal, t));
      expect(o.path).toBe(out.path);
      expect(o.note).toBe(out.note);
    }
    expect(map.grids).toBe(1);
  });
  it('counts its work: one plan, the planning grid cells, and grid/plan times within the wall time', () => {
    const p = new GridPlanner();
    // grid() takes at least 2 ms, so the time in it is measurable.
    const map = new TestMap(room(), 1, 2);
    const goal = { x: 3, y: 1.5 };
    const t0 = performance.now();
    step(p, map, pose(1, 1.5), goal, 0);
    const wall = performance.now() - t0;
    expect(p.stats.plans).toBe(1);
    const pg = toPlanningGrid(room(), [pose(1, 1.5), goal], DEFAULT_PLANNING_GRID);
    expect(p.stats.cells).toBe(pg.width * pg.height);
    expect(p.stats.gridMs).toBeGreaterThanOrEqual(2);
    expect(p.stats.gridMs).toBeLessThanOrEqual(wall);
    expect(p.stats.planMs).toBeGreaterThan(0);
    expect(p.stats.planMs).toBeLessThanOrEqual(wall);
    expect(p.stats.gridMs + p.stats.planMs).toBeLessThanOrEqual(wall);
  });
  it('after reset plans again at once (a retry), and to the new goal', () => {
    const p = new GridPlanner();
    const map = new TestMap(room());
    drive(step(p, map, pose(1, 1.5), { x: 3, y: 1.5 }, 0));
    p.reset();
    const out = drive(step(p, map, pose(1, 1.5), { x: 3, y: 2 }, 0.2));
    expect(out.note).toMatch(/^plan #2 \(retry\): /);
    expect(out.path![out.path!.length - 1]).toEqual({ x: 3, y: 2 });
    expect(map.grids).toBe(2);
  });
});

describe('GridPlanner: when it plans again', () => {
  // An enclosed goal: a closed 1 m box in a 4 × 4 m room.
  const enclosed = (): OccupancyGrid =>
    boxGrid(4, 4, 0.05, [
      [2.5, 2.5, 3.5, 2.55],
      [2.5, 3.45, 3.5, 3.5],
      [2.5, 2.5, 2.55, 3.5],
      [3.45, 2.5, 3.5, 3.5],
    ]);
  it('after a failed plan, retries once 0.6 s have passed since it, not sooner', () => {
    const goal = { x: 3, y: 3 };
    const p = new GridPlanner();
    const map = new TestMap(enclosed());
    step(p, map, pose(1, 1), goal, 0);
    step(p, map, pose(1, 1), goal, 0.5);
    expect(map.grids).toBe(1);
    // 0.6 − 0 is exactly the retry period.
    step(p, map, pose(1, 1), goal, 0.6);
    expect(map.grids).toBe(2);
    // Counted from the failed plan's time, not from 0: a first plan at 8 s waits until 8.6 s.
    const q = new GridPlanner();
    const m2 = new TestMap(enclosed());
    step(q, m2, pose(1, 1), goal, 8);
    step(q, m2, pose(1, 1), goal, 8.5);
    expect(m2.grids).toBe(1);
    step(q, m2, pose(1, 1), goal, 8.75);
    expect(m2.grids).toBe(2);
  });
  it('says why no path fits: the robot width, the cells searched, no narrow place looked at', () => {
    const p = new GridPlanner();
    const out = drive(step(p, new TestMap(enclosed()), pose(1, 1), { x: 3, y: 3 }, 0));
    // Width 2 × (0.15 + 0.035) = 0.37 m; no narrow place (the box's walls are solid).
    expect(out.note).toMatch(
      /^no path yet \(no path through free or unknown space from \(1\.00, 1\.00\) to the goal \(3\.00, 3\.00\) for the robot's 0\.37 m \(searched \d+ cells of 0\.05 m; 0 narrow places looked at from within 0\.8 m and found too narrow\)\); looking around$/,
    );
  });
  it('a robot boxed in by obstacles is told so, not that no path exists', () => {
    // A 0.3 m closed box around the robot: every cell within 0.2 m of a wall, no way out within 0.6 m.
    const g = boxGrid(4, 4, 0.05, [
      [0.85, 0.85, 1.15, 0.9],
      [0.85, 1.1, 1.15, 1.15],
      [0.85, 0.85, 0.9, 1.15],
      [1.1, 0.85, 1.15, 1.15],
    ]);
    const p = new GridPlanner();
    const map = new TestMap(g);
    let out = step(p, map, pose(1, 1), { x: 3, y: 3 }, 0);
    expect(noteOf(out)).toBe('no path yet (the robot at (1.00, 1.00) is boxed in by obstacles closer than its radius); looking around');
    for (let k = 1; k <= 20 && out.kind === 'drive'; k++) out = step(p, map, pose(1, 1), { x: 3, y: 3 }, k * 0.2);
    expect(out).toMatchObject({ kind: 'unreachable' });
    if (out.kind === 'unreachable') expect(out.why).toMatch(/^the robot at \(1\.00, 1\.00\) is boxed in by obstacles closer than its radius for 3\.\d s of map updates$/);
  });
  it('a changed map is planned for once replanPeriod (1 s) has passed, not before', () => {
    const p = new GridPlanner();
    const map = new TestMap(room());
    const goal = { x: 3, y: 1.5 };
    step(p, map, pose(1, 1.5), goal, 0);
    map.version = 2;
    step(p, map, pose(1, 1.5), goal, 0.2);
    step(p, map, pose(1, 1.5), goal, 0.5);
    expect(map.grids).toBe(1);
    const out = drive(step(p, map, pose(1, 1.5), goal, 1));
    expect(map.grids).toBe(2);
    expect(out.note).toMatch(/^plan #2 \(map changed\)/);
  });
  it('on a larger map the period stretches to cells / gridBudgetCellsPerS', () => {
    // 80 × 60 = 4800 cells at 2400 cells/s: 2 s between the replanPeriod (1 s) and maxReplanPeriod (4 s).
    const p = new GridPlanner({ gridBudgetCellsPerS: 2400 });
    const map = new TestMap(room());
    const goal = { x: 3, y: 1.5 };
    step(p, map, pose(1, 1.5), goal, 0);
    map.version = 2;
    step(p, map, pose(1, 1.5), goal, 1);
    step(p, map, pose(1, 1.5), goal, 1.5);
    expect(map.grids).toBe(1);
    step(p, map, pose(1, 1.5), goal, 2);
    expect(map.grids).toBe(2);
  });
  it('a robot off its path replans after 0.4 s, and only when farther than maxCrossTrack', () => {
    const goal = { x: 3, y: 1.5 };
    // The path is the straight line y = 1.5 from (1, 1.5): (2, 1.9) is 0.4 off it.
    const p = new GridPlanner({ maxCrossTrack: 0.25 });
    const map = new TestMap(room());
    step(p, map, pose(1, 1.5), goal, 0);
    step(p, map, pose(2, 1.9), goal, 0.2);
    expect(map.grids).toBe(1);
    const out = drive(step(p, map, pose(2, 1.9), goal, 0.4));
    expect(map.grids).toBe(2);
    expect(out.note).toMatch(/^plan #2 \(off the path\)/);
    // Exactly maxCrossTrack off (1.75 − 1.5 = 0.25, both exact): still on the path.
    const q = new GridPlanner({ maxCrossTrack: 0.25 });
    const m2 = new TestMap(room());
    step(q, m2, pose(1, 1.5), goal, 0);
    step(q, m2, pose(2, 1.75), goal, 0.5);
    expect(m2.grids).toBe(1);
    step(q, m2, pose(2, 1.8), goal, 0.6);
    expect(m2.grids).toBe(2);
  });
  it('a return within body radius + half the smaller margin (0.1675 m) of the path ahead replans; one farther does not', () => {
    const goal = { x: 3, y: 1.5 };
    for (const [side, blocked] of [
      [0.16, true],
      [0.17, false],
    ] as const) {
      const p = new GridPlanner();
      const map = new TestMap(room());
      step(p, map, pose(1, 1.5), goal, 0);
      // 0.6 m ahead of the robot, `side` to the left of the straight path.
      const out = drive(step(p, map, pose(1, 1.5), goal, 0.4, scanOf([0.6, side])));
      expect(map.grids, `return ${side} m off the path`).toBe(blocked ? 2 : 1);
      if (blocked) expect(out.note).toMatch(/^plan #2 \(path blocked\)/);
    }
  });
});

describe('GridPlanner: keeping the route when the map changes', () => {
  const goal3 = { x: 3.5, y: ROW30 };
  const start = pose(0.5, ROW30);
  /** Plans on `first`, then swaps the map for `second` (a new version) and replans at 1 s; returns the second note. */
  function replanOn(first: OccupancyGrid, second: OccupancyGrid, goal: Point2 = goal3, at: Pose2 = start, options = {}): { first: PlannerOutput; out: PlannerOutput } {
    const p = new GridPlanner(options);
    const map = new TestMap(first);
    const a = step(p, map, at, goal, 0);
    map.g = second;
    map.version = 2;
    const out = step(p, map, at, goal, 1);
    expect(map.grids).toBe(2);
    return { first: a, out };
  }
  it('keeps a route still open and no longer than 1.2 × the new one + 0.3 m (3 m and 1 m paths)', () => {
    // Same map, same pose: the new route is as long as the one left (3 m ≤ 3.9; 1 m ≤ 1.5).
    const r3 = replanOn(room(), room());
    expect(noteOf(r3.out)).toBe('plan #2 (map changed): kept the route (still open, no shorter one)');
    expect(drive(r3.out).path).toBe(drive(r3.first).path);
    const r1 = replanOn(room(), room(), { x: 1.5, y: ROW30 });
    expect(noteOf(r1.out)).toBe('plan #2 (map changed): kept the route (still open, no shorter one)');
  });
  it('drops a route a new wall cuts, for the way round it', () => {
    // A wall across the straight line at x = 2, y ∈ [1, 2]: the new path goes round it.
    const cut = boxGrid(4, 3, 0.05, [[2, 1, 2.05, 2]]);
    const r = replanOn(room(), cut);
    const out = drive(r.out);
    expect(out.note).toMatch(/^plan #2 \(map changed\): \d\.\d\d m$/);
    expect(out.path).not.toBe(drive(r.first).path);
    expect(out.path!.some((q) => Math.abs(q.y - ROW30) > 0.4)).toBe(true);
  });
  it('drops a detour once a much shorter way opens', () => {
    // A wall at x = 2 from the floor to y = 2.5: the way is round its top (about 4.5 m); then it is gone (2 m).
    const detour = boxGrid(4, 3, 0.05, [[2, 0, 2.05, 2.5]]);
    const goal = { x: 3, y: 0.5 };
    const r = replanOn(detour, room(), goal, pose(1, 0.5));
    expect(drive(r.first).path!.some((q) => q.y > 2)).toBe(true);
    const out = drive(r.out);
    // 2 m < (4.5 − 0.3) / 1.2: the new route is clearly shorter.
    expect(out.note).toBe('plan #2 (map changed): 2.00 m');
  });
  it('keeps a comfortable route that is still open at the tight margin though the new map narrows it below comfortable', () => {
    // Margin 0.1: comfortable needs 0.25 m of clearance, tight 0.185. A cell 4 rows (0.2 m) above
    // the path's row at x = 2 leaves the path 0.2 m: below comfortable, above tight.
    const near = room();
    near.data[34 * near.width + 40] = 100;
    const r = replanOn(room(), near, goal3, start, { margin: 0.1 });
    expect(noteOf(r.out)).toBe('plan #2 (map changed): kept the route (still open, no shorter one)');
  });
});

describe('GridPlanner: tiers in its notes', () => {
  it('a gap only the tight margin fits is said to be tight, and kept as such', () => {
    // Margin 0.1: comfortable needs 0.25 m; a 7-cell gap leaves 0.2 m at its centre (tight needs 0.185).
    const p = new GridPlanner({ margin: 0.1 });
    const map = new TestMap(wallWithGap(7));
    const goal = { x: 3, y: ROW30 };
    const out = drive(step(p, map, pose(1, ROW30), goal, 0));
    expect(out.note).toBe('plan #1 (first plan): 2.00 m, tight margin');
    map.version = 2;
    expect(noteOf(step(p, map, pose(1, ROW30), goal, 1))).toBe('plan #2 (map changed): kept the route (tight margin, still open, no shorter one)');
  });
});

describe('GridPlanner: speed in a narrow place', () => {
  // Default options; a 7-cell gap: 0.2 m clearance at its centre, 0.015 m beyond the 0.185 needed
  // (below narrowSlackLow 0.02): narrowSpeed there. Comfortable (0.2 is not below 0.2).
  const goal = { x: 3, y: ROW30 };
  function planned(options = {}): { p: GridPlanner; map: TestMap; first: PlannerOutput } {
    const p = new GridPlanner(options);
    const map = new TestMap(wallWithGap(7));
    const first = step(p, map, pose(1, ROW30), goal, 0);
    return { p, map, first };
  }
  it('far from the gap it drives at full speed with no narrow-place note', () => {
    const { first } = planned();
    const out = drive(first);
    expect(out.note).toBe('plan #1 (first plan): 2.00 m');
    expect(out.cmd.left).toBeGreaterThan(DEFAULT_GRID_PLANNER.narrowSpeed);
  });
  it('within 0.5 m before the gap, in it, and a body radius past it, it creeps at narrowSpeed and steers by the scan', () => {
    // 0.4 m before the gap's centre (x = 2.025), 0.1 m into it, 0.125 m past it.
    for (const x of [1.6, 2.0, 2.15]) {
      const { p, map } = planned();
      const out = drive(step(p, map, pose(x, ROW30), goal, 0.2));
      expect(out.note, `at x = ${x}`).toBe('plan #1 (first plan): 2.00 m; narrow place: through (0°)');
      expect(out.cmd.left).toBeCloseTo(DEFAULT_GRID_PLANNER.narrowSpeed, 9);
      expect(out.cmd.right).toBeCloseTo(DEFAULT_GRID_PLANNER.narrowSpeed, 9);
    }
  });
  it('between full and narrow room the speed falls linearly, from the follower top speed', () => {
    // At x = 1.37 the window reaches x = 1.87 (column 37): clearance √(3² + 4²) cells = 0.25 m,
    // slack 0.25 − 0.185 = 0.065: v = 0.1 + (0.2 − 0.1) × (0.065 − 0.02) / (0.1 − 0.02) = 0.15625 with a 0.2 m/s follower.
    const { p, map } = planned({ follower: { ...DEFAULT_GRID_PLANNER.follower, maxLinear: 0.2 } });
    const out = drive(step(p, map, pose(1.37, ROW30), goal, 0.2));
    expect(out.note).toMatch(/narrow place: through/);
    expect(out.cmd.left).toBeCloseTo(0.15625, 6);
  });
  it('turns on the spot toward the path when it faces away from it, saying by how much', () => {
    const { p, map } = planned();
    // Heading 0.5 rad left of the path (which runs along +x): the chosen direction is −0.5 rad = −29°.
    const out = drive(step(p, map, pose(1.6, ROW30, 0.5), goal, 0.2));
    expect(out.note).toBe('plan #1 (first plan): 2.00 m; narrow place: turning (-29°)');
    // Turning clockwise on the spot at the top narrow turn rate (gain 2 × 0.5 > 0.8 rad/s).
    expect(out.cmd.left).toBeCloseTo(0.8 * (DEFAULT_ROBOT.wheelBase / 2), 9);
    expect(out.cmd.right).toBeCloseTo(-0.8 * (DEFAULT_ROBOT.wheelBase / 2), 9);
  });
  it('heads for the path point narrowLookahead ahead, not for the direction of the path', () => {
    const { p, map } = planned();
    // 0.05 m left of the path, facing +x: the point 0.2 m ahead on it lies atan(0.05 / 0.2) = 14° to the right.
    const out = drive(step(p, map, pose(1.6, ROW30 + 0.05), goal, 0.2));
    expect(out.note).toBe('plan #1 (first plan): 2.00 m; narrow place: turning (-14°)');
  });
  it('in a narrow place it aims at the next corner of the path, not past it', () => {
    // From low left to high right the path bends into the gap's row before it.
    const p = new GridPlanner();
    const map = new TestMap(wallWithGap(7));
    const path = drive(step(p, map, pose(1, 0.8), { x: 3, y: 2.2 }, 0)).path!;
    const k = path.findIndex((q, i) => i > 0 && Math.abs(q.y - ROW30) < 1e-6);
    const [a, v, b] = [path[k - 1]!, path[k]!, path[k + 1]!];
    const heading = Math.atan2(v.y - a.y, v.x - a.x);
    // The corner turns by more than 20°, and its next leg runs through the gap.
    expect(Math.abs(Math.atan2(b.y - v.y, b.x - v.x) - heading)).toBeGreaterThan(0.35);
    // 0.1 m before the corner, facing along the leg: the corner is dead ahead (0°), although
    // the path 0.2 m on lies beyond it.
    const at = pose(v.x - 0.1 * Math.cos(heading), v.y - 0.1 * Math.sin(heading), heading);
    const out = drive(step(p, map, at, { x: 3, y: 2.2 }, 0.2));
    expect(out.note).toMatch(/narrow place: through \(-?0°\)$/);
  });
  it('steers clear by body radius + 0.95 × tight margin (0.18325 m) of what the scan shows', () => {
    // Returns 0.175 m either side, 0.15 m ahead: inside the disc, so straight ahead is not open.
    const { p, map } = planned();
    const tightOut = drive(step(p, map, pose(1.85, ROW30), goal, 0.2, scanOf([0.15, 0.175], [0.15, -0.175])));
    expect(tightOut.note).not.toMatch(/through/);
    expect(tightOut.cmd.left).toBeLessThan(DEFAULT_GRID_PLANNER.narrowSpeed);
    // Returns 0.185 m either side, 0.1 m ahead: just outside the disc, straight ahead is open.
    const q = planned();
    const wideOut = drive(step(q.p, q.map, pose(1.85, ROW30), goal, 0.2, scanOf([0.1, 0.185], [0.1, -0.185])));
    expect(wideOut.note).toMatch(/narrow place: through \(0°\)$/);
  });
});

describe('GridPlanner: going to look at a narrow place', () => {
  // Default options; a 5-cell gap: 0.15 m clearance at its centre, below tight (0.185) but above
  // lookClearance (0.1): no search fits, the look search leads to it. Its first cell narrower
  // than tight along row 30 is column 38 (√(2² + 3²) cells = 0.18 m), centre x = 1.925.
  const goal = { x: 3, y: ROW30 };
  it('from afar it drives to look and does not replan while it is farther than lookDistance', () => {
    const p = new GridPlanner();
    const map = new TestMap(wallWithGap(5));
    // 1.4 m from the narrow place.
    const out = drive(step(p, map, pose(0.5, ROW30), goal, 0));
    expect(out.note).toMatch(/^plan #1 \(first plan\): \d\.\d\d m, going to look at a narrow place at \(1\.9\d, 1\.5\d\)$/);
    // The path stops lookBackoff (0.5 m) short of it.
    expect(out.path![out.path!.length - 1]!.x).toBeLessThan(1.925 - 0.4);
    for (let t = 0.2; t <= 2.001; t += 0.2) step(p, map, pose(0.5, ROW30), goal, t);
    expect(map.grids).toBe(1);
  });
  it('keeps going to look when the map changes but the way there is still open', () => {
    const p = new GridPlanner();
    const map = new TestMap(wallWithGap(5));
    const first = drive(step(p, map, pose(0.5, ROW30), goal, 0));
    map.version = 2;
    const out = drive(step(p, map, pose(0.5, ROW30), goal, 1));
    expect(map.grids).toBe(2);
    expect(out.note).toBe('plan #2 (map changed): kept the route (still going to look at the narrow place)');
    expect(out.path).toBe(first.path);
  });
  it('takes the way the map opens instead of going on to look', () => {
    const p = new GridPlanner();
    const map = new TestMap(wallWithGap(5));
    step(p, map, pose(0.5, ROW30), goal, 0);
    // The gap widened to 9 cells (0.25 m clearance): a comfortable way through, 2.5 m straight.
    map.g = wallWithGap(9);
    map.version = 2;
    const out = drive(step(p, map, pose(0.5, ROW30), goal, 1));
    expect(out.note).toBe('plan #2 (map changed): 2.50 m');
    expect(out.path![out.path!.length - 1]).toEqual(goal);
  });
  it('within lookDistance, looks for exactly lookScans (5) scans, at least 0.4 s after the plan, then settles it', () => {
    // 0.625 m from the narrow place. Scans 1..4 after the plan: no replan; the 5th at 0.25 s is too
    // soon after the plan (0.4 s); at 0.4 s (6 scans) it looks.
    const p = new GridPlanner();
    const map = new TestMap(wallWithGap(5));
    const at = pose(1.3, ROW30);
    expect(drive(step(p, map, at, goal, 0)).note).toMatch(/going to look/);
    for (const t of [0.05, 0.1, 0.15, 0.2, 0.25]) expect(drive(step(p, map, at, goal, t)).path).toBeDefined();
    expect(map.grids).toBe(1);
    const out = step(p, map, at, goal, 0.4);
    expect(map.grids).toBe(2);
    expect(noteOf(out)).toMatch(/^no path yet \(no path through .* for the robot's 0\.37 m \(searched \d+ cells of 0\.05 m; 1 narrow place looked at from within 0\.8 m and found too narrow\)\); looking around$/);
    // Then unreachable once unreachableConfirm (3 s) has passed.
    let last = out;
    for (let t = 0.6; t < 3.5 && last.kind === 'drive'; t += 0.2) last = step(p, map, at, goal, t);
    expect(last.kind).toBe('unreachable');
    // Spaced 0.1 s apart from 0.4 s on: the 5th scan (0.8 s) is the one that looks.
    const q = new GridPlanner();
    const m2 = new TestMap(wallWithGap(5));
    step(q, m2, at, goal, 0);
    for (const t of [0.4, 0.5, 0.6, 0.7]) expect(drive(step(q, m2, at, goal, t)).note).toMatch(/going to look/);
    expect(m2.grids).toBe(1);
    expect(noteOf(step(q, m2, at, goal, 0.8))).toMatch(/^no path yet .*1 narrow place looked at/);
    expect(m2.grids).toBe(2);
  });
  it('counts a scan at exactly lookDistance from the narrow place as near, and settles it from there', () => {
    // The narrow place is the centre of the map's cell (38, 30), a cell of the planning grid (which
    // pads the map); lookDistance is set to the robot's distance from it, computed the same way.
    const at = pose(1.3, ROW30);
    const pg = toPlanningGrid(wallWithGap(5), [at, goal], DEFAULT_PLANNING_GRID);
    const centre = (origin: number, mapCell: number): number => origin + (Math.round(-origin / pg.resolution) + mapCell + 0.5) * pg.resolution;
    const pinch = { x: centre(pg.originX, 38), y: centre(pg.originY, 30) };
    const d = Math.hypot(pinch.x - at.x, pinch.y - at.y);
    const p = new GridPlanner({ lookDistance: d });
    const map = new TestMap(wallWithGap(5));
    expect(noteOf(step(p, map, at, goal, 0))).toMatch(/going to look at a narrow place at \(1\.9\d, 1\.5\d\)/);
    for (const t of [0.4, 0.5, 0.6, 0.7]) step(p, map, at, goal, t);
    expect(noteOf(step(p, map, at, goal, 0.8))).toMatch(/^no path yet .*1 narrow place looked at/);
  });
  it('after settling one narrow place, goes to look at the next one, however far', () => {
    // A second 5-cell gap round row 8 (y = 0.425), 1.27 m from the robot: beyond lookDistance, so
    // it is not settled in the same plan.
    const p = new GridPlanner();
    const map = new TestMap(wallWithGap(5, [6, 10]));
    const at = pose(1.3, ROW30);
    step(p, map, at, goal, 0);
    let out: PlannerOutput = { kind: 'done' };
    for (const t of [0.1, 0.2, 0.3, 0.4, 0.5]) out = step(p, map, at, goal, t);
    expect(map.grids).toBe(2);
    expect(noteOf(out)).toMatch(/^plan #2 \(looked at the narrow place\): \d\.\d\d m, going to look at a narrow place at \(1\.9\d, 0\.4\d\)$/);
  });
});

describe('GridPlanner: waiting where the map lets it go near a blocked goal', () => {
  // A 0.8 m block on the goal: the plan goes to the nearest open cell near it (the same cell from
  // any start) and waits there once within goalTolerance of it.
  const big = (): OccupancyGrid => boxGrid(4, 4, 0.05, [[2.1, 1.6, 2.9, 2.4]]);
  const goal = { x: 2.5, y: 2 };
  it('at exactly goalTolerance from the end of the approach it stops and looks around', () => {
    const end = drive(step(new GridPlanner(), new TestMap(big()), pose(1.3, 2), goal, 0)).path!.at(-1)!;
    const at = pose(end.x + 0.1, end.y);
    const d = Math.hypot(end.x - at.x, end.y - at.y);
    // Just beyond the tolerance: the same approach, driven.
    const short = drive(step(new GridPlanner({ goalTolerance: d * 0.9 }), new TestMap(big()), at, goal, 0));
    expect(short.path!.at(-1)).toEqual(end);
    const out = step(new GridPlanner({ goalTolerance: d }), new TestMap(big()), at, goal, 0);
    expect(noteOf(out)).toBe('no path yet (the goal (2.50, 2.00) lies on an obstacle); looking around');
  });
});
