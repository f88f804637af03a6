/**
 * Does a gap keep its width on the planner's grid? A robot drives along a wall with a gap in it
 * (GridSlam and SeedSlam, realistic noise) and stops a metre in front of the gap; the planner's
 * grid (the SLAM map with the latest scans on top) must show the gap as wide as it is, within a
 * few centimetres: a 0.50 m gap must not close, a 0.25 m one must not open. The walls are drawn
 * at an angle to the map's cells, and gaps stand in the middle of a wall or against a corner.
 */
import { describe, expect, it } from 'vitest';
import type { Planner, PlannerInput, PlannerOutput } from '../../src/core/contracts.js';
import { twistToWheels } from '../../src/core/drive.js';
import { DEFAULT_ROBOT } from '../../src/core/params.js';
import { compose, inverse, type Point2, type Pose2 } from '../../src/core/pose.js';
import { runMission } from '../../src/pilot/mission.js';
import type { PlacedScan } from '../../src/planner/evidence.js';
import { prepareGrid } from '../../src/planner/plan-path.js';
import { DEFAULT_PLANNING_GRID, OCCUPIED, type PlanningGrid } from '../../src/planner/planning-grid.js';
import { purePursuit } from '../../src/planner/pure-pursuit.js';
import { makeScene } from '../../src/scene/defaults.js';
import type { Wall } from '../../src/scene/types.js';
import { box, wallWithGap } from '../../src/scene/walls.js';
import { createSlam } from '../../src/slam/index.js';

/** Follows fixed waypoints (map frame) and stops at the last: a drive past the gap. */
class Waypoints implements Planner {
  readonly name = 'waypoints';
  private segment = 0;
  constructor(private readonly path: Point2[]) {}
  step(i: PlannerInput): PlannerOutput {
    const pp = purePursuit(i.pose, this.path, this.segment, DEFAULT_ROBOT);
    this.segment = pp.segment;
    if (pp.remaining < 0.05) return { kind: 'done' };
    return { kind: 'drive', cmd: twistToWheels(pp.v, pp.w, DEFAULT_ROBOT) };
  }
  reset(): void {}
}

/** Exact distance from (x, y) to the nearest obstacle of the planning grid: its measured points, or its occupied cells' centres. */
function clearanceAt(g: PlanningGrid, x: number, y: number): number {
  let best = Infinity;
  for (let i = 0; i < g.state.length; i++) {
    if (g.state[i] !== OCCUPIED) continue;
    const pts = g.points.get(i);
    if (pts) {
      for (let k = 0; k < pts.length; k += 2) best = Math.min(best, Math.hypot(pts[k]! - x, pts[k + 1]! - y));
    } else {
      const cx = i % g.width;
      const cy = (i - cx) / g.width;
      best = Math.min(best, Math.hypot(g.originX + (cx + 0.5) * g.resolution - x, g.originY + (cy + 0.5) * g.resolution - y));
    }
  }
  return best;
}

interface GapCase {
  name: string;
  width: number;
  /** The wall's direction [rad] in the world, and where along it (from its start) the gap begins [m]. */
  angle: number;
  at: number;
}

/**
 * A 6 × 6 m room crossed by a 5 m wall through its centre at `angle`, with the gap; the robot
 * starts 1 m to one side of the wall, drives along it past the gap and stops facing the gap
 * from 1 m. Returns the planner's grid then and the gap's two edges (map frame).
 */
async function gapOnPlannerGrid(c: GapCase, slam: 'grid' | 'seed', seed: number): Promise<{ grid: PlanningGrid; a: Point2; b: Point2 }> {
  const u = { x: Math.cos(c.angle), y: Math.sin(c.angle) };
  const n = { x: -u.y, y: u.x };
  const at = (s: number, d: number): Point2 => ({ x: 3 + u.x * (s - 2.5) + n.x * d, y: 3 + u.y * (s - 2.5) + n.y * d });
  const w0 = at(0, 0);
  const w1 = at(5, 0);
  // The wall's ends stand on two short cross walls, so a gap at an end is against a corner.
  const walls: Wall[] = [...box(0, 0, 6, 6), ...wallWithGap(w0, w1, c.at, c.width), [at(0, -0.6).x, at(0, -0.6).y, at(0, 0.6).x, at(0, 0.6).y], [at(5, -0.6).x, at(5, -0.6).y, at(5, 0.6).x, at(5, 0.6).y]];
  const mid = c.at + c.width / 2;
  const start: Pose2 = { ...at(Math.max(0.6, mid - 1.6), -1), theta: c.angle };
  const scene = makeScene({ name: c.name, walls, start, goal: at(mid, 1), seed });
  const toMap = inverse(start);
  const inMap = (p: Point2): Point2 => compose(toMap, { x: p.x, y: p.y, theta: 0 });
  const route = [at(Math.max(0.6, mid - 1.6), -1), at(Math.min(4.4, mid + 1), -1), at(mid, -1.05)].map(inMap);
  const engine = createSlam(slam, {});
  const recent: PlacedScan[] = [];
  let pose: Pose2 = { x: 0, y: 0, theta: 0 };
  await runMission(scene, {
    planner: new Waypoints(route),
    slam: engine,
    seed,
    maxSeconds: 60,
    skipShortest: true,
    onStep: (f) => {
      recent.push({ pose: { ...f.pose }, scan: { ...f.scan, ranges: f.scan.ranges } });
      if (recent.length > 5) recent.shift();
      pose = f.pose;
    },
  });
  const prep = prepareGrid(engine.map.grid(), pose, inMap(at(mid, 1)), DEFAULT_PLANNING_GRID, recent);
  return { grid: prep.grid, a: inMap(at(c.at, 0)), b: inMap(at(c.at + c.width, 0)) };
}

/** The widest disc the planner's grid lets through the gap, centred on the wall's line [m]. */
function widthOnGrid(g: PlanningGrid, a: Point2, b: Point2): number {
  let best = 0;
  for (let t = 0; t <= 1; t += 0.01) best = Math.max(best, clearanceAt(g, a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t));
  return 2 * best;
}

const CASES: GapCase[] = [
  { name: '0.50 m gap mid-wall, wall at 17°', width: 0.5, angle: 0.3, at: 2.25 },
  { name: '0.50 m gap against a corner, wall at 45°', width: 0.5, angle: Math.PI / 4, at: 0 },
  { name: '0.25 m gap mid-wall, wall at 17°', width: 0.25, angle: 0.3, at: 2.4 },
];

describe("gaps keep their width on the planner's grid", () => {
  for (const slam of ['grid', 'seed'] as const) {
    for (const c of CASES) {
      it(`${c.name}, ${slam} SLAM`, async () => {
        for (const seed of [1, 2]) {
          const { grid, a, b } = await gapOnPlannerGrid(c, slam, seed);
          const w = widthOnGrid(grid, a, b);
          expect(Math.abs(w - c.width), `seed ${seed}: ${w.toFixed(3)} m on the grid`).toBeLessThan(0.035);
        }
      }, 60_000);
    }
  }
});
