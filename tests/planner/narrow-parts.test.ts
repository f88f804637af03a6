/**
 * The parts that keep a narrow passage open and drive through it: the latest scans on the map,
 * clearance to measured points, steering by the scan, and looking at a narrow place before
 * giving up.
 */
import { describe, expect, it } from 'vitest';
import { pathSamples } from './path-samples.js';
import type { SlamMap } from '../../src/core/contracts.js';
import { Rng } from '../../src/core/rng.js';
import type { OccupancyGrid, Scan } from '../../src/core/types.js';
import { applyEvidence } from '../../src/planner/evidence.js';
import { GridPlanner } from '../../src/planner/grid.js';
import { searchTiers } from '../../src/planner/grid-tiers.js';
import { aStar } from '../../src/planner/a-star.js';
import { inflate } from '../../src/planner/inflation.js';
import { searchPath } from '../../src/planner/plan-path.js';
import { SettledPassages } from '../../src/planner/passages.js';
import { clearanceField } from '../../src/planner/inflation.js';
import { freeAlong, narrowSteer, DEFAULT_NARROW_STEER } from '../../src/planner/narrow-steer.js';
import { addObstaclePoint, cellIndex, FREE, OCCUPIED, toPlanningGrid, type PlanningGrid } from '../../src/planner/planning-grid.js';
import { boxGrid } from './grids.js';

const opts = { resolution: 0.05, occupiedThreshold: 65, freeThreshold: 20, padding: 0 };

/**
 * A scan from (0, 0, 0) of the wall x = wx for |y| > gap/2 (one beam a degree), and through the
 * gap of a far wall at x = far.
 */
function scanOfWallWithGap(wx: number, gap: number, far: number): Scan {
  const ranges = new Float32Array(360).fill(NaN);
  for (let i = 0; i < 360; i++) {
    const a = (i * Math.PI) / 180;
    const c = Math.cos(a);
    if (c <= 0.05) continue;
    const r = wx / c;
    ranges[i] = Math.abs(r * Math.sin(a)) > gap / 2 ? r : far / c;
  }
  return { stamp: 0, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges };
}

describe('the latest scans on the planning grid', () => {
  it('reopen a doorway the map drew shut and put the door jambs where the beams ended', () => {
    // The map: a wall at x = 1.5 all the way across, the door in it closed.
    const map = boxGrid(3, 3, 0.05, [[1.5, 0, 1.55, 3]], 0);
    const pg = toPlanningGrid(map, [], opts);
    const door = cellIndex(pg, { x: 1.52, y: 1.5 });
    expect(pg.state[door]).toBe(OCCUPIED);
    // The robot at (0.5, 1.5) sees the wall at x = 1.52 with a 0.5 m door in it, and through
    // the door the far wall at x = 2.9. (A beam that returns nothing clears nothing: it may be a dropout.)
    applyEvidence(pg, [{ pose: { x: 0.5, y: 1.5, theta: 0 }, scan: scanOfWallWithGap(1.02, 0.5, 2.4) }]);
    expect(pg.state[door]).toBe(FREE);
    expect(pg.state[cellIndex(pg, { x: 1.52, y: 1.9 })]).toBe(OCCUPIED);
    // The returns are points exactly on the wall, not cell centres.
    const jamb = pg.points.get(cellIndex(pg, { x: 1.52, y: 1.77 }));
    expect(jamb).toBeDefined();
    for (let k = 0; k < jamb!.length; k += 2) expect(jamb![k]!).toBeCloseTo(1.52, 4);
  });
});

describe('clearance', () => {
  it('is the distance to the nearest measured point, within millimetres, wherever it matters', () => {
    const rng = new Rng(3);
    const g: PlanningGrid = toPlanningGrid(boxGrid(2, 2, 0.05, [], 0), [], opts);
    g.state.fill(FREE);
    const pts: [number, number][] = [];
    for (let k = 0; k < 60; k++) {
      const p: [number, number] = [rng.uniform(0.3, 1.7), rng.uniform(0.3, 1.7)];
      pts.push(p);
      addObstaclePoint(g, p[0], p[1]);
    }
    const c = clearanceField(g);
    let worst = 0;
    for (let i = 0; i < c.length; i++) {
      if (g.state[i] === OCCUPIED) continue;
      const x = g.originX + ((i % g.width) + 0.5) * g.resolution;
      const y = g.originY + (Math.floor(i / g.width) + 0.5) * g.resolution;
      const exact = Math.min(...pts.map(([px, py]) => Math.hypot(px - x, py - y)));
      if (exact < 0.25) worst = Math.max(worst, Math.abs(c[i]! - exact));
    }
    expect(worst).toBeLessThan(0.004);
  });
});

describe('steering through a narrow place by the scan', () => {
  /** Points of the two sides of a channel along +x, `width` wide, its axis `offset` to the robot's left. */
  function channel(width: number, offset: number): Float64Array {
    const out: number[] = [];
    for (let x = -0.2; x <= 1; x += 0.01) out.push(x, offset + width / 2, x, offset - width / 2);
    return Float64Array.from(out);
  }
  const o = { ...DEFAULT_NARROW_STEER, radius: 0.183, speed: 0.1 };

  it('drives straight down a 0.45 m channel it is centred in', () => {
    const st = narrowSteer(channel(0.45, 0), 0, 0.5, o);
    expect(st.action).toBe('through');
    expect(st.v).toBeGreaterThan(0);
    expect(Math.abs(st.dir)).toBeLessThan(0.02);
  });
  it('4 cm off the axis, the path pointing 6° towards the near side: takes the nearest direction clear of it', () => {
    // The axis is 4 cm to the robot's left: the right side is the near one, 1.5 cm beyond the disc.
    const pts = channel(0.45, 0.04);
    expect(freeAlong(pts, -0.1, o.radius)).toBeLessThan(0.45);
    const st = narrowSteer(pts, -0.1, 0.5, o);
    expect(st.dir).toBeGreaterThan(-0.1);
    expect(freeAlong(pts, st.dir, o.radius)).toBeGreaterThanOrEqual(0.45);
  });
  it('turns on the spot to face the opening before it moves', () => {
    const st = narrowSteer(channel(0.45, 0), -0.5, 0.5, o);
    // The path points 29° to the right; down the channel, a few degrees at most, is open: turn that way first.
    expect(st.action).toBe('turning');
    expect(st.v).toBe(0);
    expect(st.w).toBeLessThan(0);
    expect(st.dir).toBeGreaterThan(-0.1);
  });
  it('boxed in ahead, backs out rather than stand still', () => {
    const pts: number[] = [];
    for (let a = -1.2; a <= 1.2; a += 0.02) pts.push(0.2 * Math.cos(a), 0.2 * Math.sin(a));
    const st = narrowSteer(Float64Array.from(pts), 0, 0.5, o);
    expect(st.action).toBe('backing');
    expect(st.v).toBeLessThan(0);
  });
});

describe('looking at a narrow place before giving up', () => {
  // The planner sees the room through its map alone here: the scans return nothing.
  const scanOf = (): Scan => ({ stamp: 0, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges: new Float32Array(360).fill(NaN) });
  const mapOf = (g: OccupancyGrid, v: number): SlamMap => ({ lines: () => [], grid: () => g, version: v });

  it('goes to a 0.3 m gap it cannot fit through, looks, settles it, and only then says unreachable', () => {
    // A 4 × 4 m room split at x = 2 by a wall with one 0.3 m gap (y 1.85–2.15): the goal beyond.
    const g = boxGrid(4, 4, 0.05, [
      [2, 0, 2.05, 1.85],
      [2, 2.15, 2.05, 4],
    ]);
    const p = new GridPlanner();
    const goal = { x: 3, y: 2 };
    let pose = { x: 0.8, y: 2, theta: 0 };
    let out = p.step({ pose, map: mapOf(g, 1), scan: scanOf(), goal, time: 0 });
    expect(out.kind).toBe('drive');
    if (out.kind === 'drive') expect(out.note).toMatch(/going to look at a narrow place at \((1\.9|2\.0)\d, (1\.9|2\.0)\d\)/);
    // It would drive there; put it 0.5 m short of the gap and let it look for a while.
    pose = { x: 1.5, y: 2, theta: 0 };
    let t = 0;
    const notes: string[] = [];
    while (out.kind === 'drive' && t < 20) {
      t += 0.2;
      out = p.step({ pose, map: mapOf(g, 1 + Math.round(t * 5)), scan: scanOf(), goal, time: t });
      if (out.kind === 'drive' && out.note) notes.push(out.note);
    }
    expect(out.kind).toBe('unreachable');
    if (out.kind === 'unreachable') expect(out.why).toMatch(/for the robot's 0\.37 m .*1 narrow place looked at from within 0\.8 m and found too narrow\) for 3\.\d s/);
    expect(p.stats.settled).toBe(1);
    // Looking took its 5 scans (1 s) before the 3 s wait began.
    expect(t).toBeGreaterThan(3.9);
    expect(notes.some((n) => /looking around/.test(n))).toBe(true);
  });
});

describe('a narrow door beside the robot against a comfortable detour', () => {
  /**
   * A 6 × 4 m room split at x = 3.025 by a wall of measured points, with a door of 0.38 m
   * (y 0.435–0.815, centred on a row of cells: the tight search's 0.37 m fits, the comfortable
   * 0.40 m does not) and a wide opening from y = `openFrom` to 2.0 m or, with `openFrom` = 3,
   * to the north wall.
   */
  function room(openFrom: number): { comfortableOnly: boolean; tier: string; lengthM: number } {
    const g = toPlanningGrid(boxGrid(6, 4, 0.05, [], 0), [], opts);
    const wallTo = openFrom === 3 ? 4 : 2;
    for (let k = 0; k <= 800; k++) {
      const y = k * 0.005;
      const open = (y > 0.435 && y < 0.815) || (y > openFrom && y < wallTo);
      if (!open) addObstaclePoint(g, 3.025, y);
    }
    const prep = { grid: g, clearance: clearanceField(g) };
    const q = new GridPlanner().queries();
    const start = { x: 2.5, y: 0.625 };
    const goal = { x: 3.5, y: 0.625 };
    const r = searchTiers(prep, start, goal, q, new SettledPassages(), 0.5);
    if (!r.ok) throw new Error(r.result.reason);
    const door = searchTiers(prep, start, goal, { ...q, tight: q.comfortable }, new SettledPassages(), 0.5);
    return { comfortableOnly: door.ok && door.tier === 'comfortable', tier: r.tier, lengthM: r.result.lengthM };
  }

  it('takes the door rather than a 6 m round trip to the far opening', () => {
    const r = room(3);
    expect(r.comfortableOnly).toBe(true); // a comfortable way round exists…
    expect(r.tier).toBe('tight'); // …but the door is the way
    expect(r.lengthM).toBeLessThan(1.3);
  });

  it('keeps its distance when the comfortable way is only a little longer', () => {
    const r = room(0.85);
    expect(r.tier).toBe('comfortable');
    expect(r.lengthM).toBeGreaterThan(1.3);
    expect(r.lengthM).toBeLessThan(2.2);
  });
});

describe('a 0.44 m channel at 45° to the cells', () => {
  // Walls y = x ± 0.22·√2 (0.44 m apart), the centre line on a diagonal of cell centres: the
  // robot's centre has a band of ±3.5 cm at the tight margin, and a staircase of cells (the
  // only way without cutting corners) needs cells 3.54 cm off the line. A 0.45 m channel on a
  // map a few millimetres off is the same case.
  const g = toPlanningGrid(boxGrid(3, 3, 0.05, [], 0), [], opts);
  const wall: [number, number][] = [];
  for (let k = 0; k <= 520; k++) {
    const x = 0.2 + k * 0.005;
    for (const off of [0.22 * Math.SQRT2, -0.22 * Math.SQRT2]) {
      addObstaclePoint(g, x, x + off);
      wall.push([x, x + off]);
    }
  }
  const prep = { grid: g, clearance: clearanceField(g) };
  const tight = new GridPlanner().queries().tight;
  const start = { x: 0.825, y: 0.825 };
  const goal = { x: 2.225, y: 2.225 };

  it('is planned straight through at the tight margin, keeping the clearance within millimetres', () => {
    const r = searchPath(prep, start, goal, tight);
    expect(r.ok).toBe(true);
    if (!r.ok) return;
    expect(r.lengthM).toBeLessThan(Math.hypot(1.4, 1.4) + 0.05);
    // Every point of the path keeps ≥ R − 4 mm from every wall point (R = 0.185 m).
    let worst = Infinity;
    for (const { x, y } of pathSamples(r.path)) for (const [px, py] of wall) worst = Math.min(worst, Math.hypot(px - x, py - y));
    expect(worst).toBeGreaterThan(tight.inflation.blockedRadius - 0.004);
  });

  it('has no way through for a search that may not cut a blocked corner', () => {
    const cm = inflate(g, tight.inflation, prep.clearance);
    const si = cellIndex(g, start);
    const gi = cellIndex(g, goal);
    const direct = aStar(cm.cost, g.width, g.height, si, gi, g.resolution, false);
    const cut = aStar(cm.cost, g.width, g.height, si, gi, g.resolution, true);
    expect(cut.path).not.toBeNull();
    // Without cuts: no path, or the long way round the walls' ends.
    expect(direct.path === null || direct.cost > 1.5 * cut.cost).toBe(true);
  });
});
