/**
 * applyEvidence / RecentScans: the latest scans on the planning grid. Checked against an
 * independent reference: a beam clears exactly the cells whose centre lies within 0.35 cell of
 * it, not behind the robot (except the robot's own cell) and no farther along it than half a
 * cell short of its return (capped at clearRange); then each finite return within markRange is
 * an obstacle point at the place it was measured. Plus the exact bounds of each of those rules,
 * the grid's edges (no wrapping into the next row), and the order "clear all, then mark all".
 */
import { describe, expect, it } from 'vitest';
import { applyEvidence, DEFAULT_EVIDENCE, RecentScans, type PlacedScan } from '../../src/planner/evidence.js';
import { addObstaclePoint, cellIndex, FREE, OCCUPIED, UNKNOWN, type PlanningGrid } from '../../src/planner/planning-grid.js';
import { Rng } from '../../src/core/rng.js';
import type { Pose2 } from '../../src/core/pose.js';
import type { Scan } from '../../src/core/types.js';

function grid(width: number, height: number, resolution: number, fill = UNKNOWN, originX = 0, originY = 0): PlanningGrid {
  return { resolution, originX, originY, width, height, state: new Uint8Array(width * height).fill(fill), points: new Map() };
}

function scan(ranges: number[], angleMin = 0, angleIncrement = Math.PI / 180): Scan {
  return { stamp: 0, angleMin, angleIncrement, rangeMin: 0.05, rangeMax: 6, ranges: Float32Array.from(ranges) };
}

const at = (g: PlanningGrid, cx: number, cy: number): number => g.state[cy * g.width + cx]!;

/** The reference: the cells a beam from (x, y) at world angle a clears when its length [m] is `len`. */
function referenceCleared(g: PlanningGrid, x: number, y: number, a: number, len: number): number[] {
  const res = g.resolution;
  const sx = Math.floor((x - g.originX) / res);
  const sy = Math.floor((y - g.originY) / res);
  if (len < 0 || sx < 0 || sy < 0 || sx >= g.width || sy >= g.height) return [];
  const dx = Math.cos(a);
  const dy = Math.sin(a);
  const out: number[] = [];
  // Only the cells around the segment can qualify (their centres lie within 0.35 cell of it).
  const ex = x + Math.max(len, 0) * dx;
  const ey = y + Math.max(len, 0) * dy;
  const x0 = Math.max(0, Math.floor((Math.min(x, ex) - g.originX) / res) - 1);
  const x1 = Math.min(g.width - 1, Math.floor((Math.max(x, ex) - g.originX) / res) + 1);
  const y0 = Math.max(0, Math.floor((Math.min(y, ey) - g.originY) / res) - 1);
  const y1 = Math.min(g.height - 1, Math.floor((Math.max(y, ey) - g.originY) / res) + 1);
  for (let cy = y0; cy <= y1; cy++)
    for (let cx = x0; cx <= x1; cx++) {
      const vx = g.originX + (cx + 0.5) * res - x;
      const vy = g.originY + (cy + 0.5) * res - y;
      const along = vx * dx + vy * dy;
      const off = Math.abs(vx * dy - vy * dx);
      const own = cx === sx && cy === sy;
      if (off <= 0.35 * res && along <= len && (along >= 0 || own)) out.push(cy * g.width + cx);
    }
  return out;
}

/** The reference applied to whole scans: states, the cells cleared, and the returns expected in each marked cell. */
function referenceApply(g: PlanningGrid, scans: readonly PlacedScan[], clearRange: number, markRange: number): { state: Uint8Array; cleared: Set<number>; marks: Map<number, [number, number][]> } {
  const state = g.state.slice();
  const cleared = new Set<number>();
  const marks = new Map<number, [number, number][]>();
  for (const { pose, scan: s } of scans)
    s.ranges.forEach((r, k) => {
      if (!Number.isFinite(r)) return;
      const a = pose.theta + s.angleMin + k * s.angleIncrement;
      for (const i of referenceCleared(g, pose.x, pose.y, a, Math.min(r - g.resolution / 2, clearRange))) {
        state[i] = FREE;
        cleared.add(i);
      }
    });
  for (const { pose, scan: s } of scans)
    s.ranges.forEach((r, k) => {
      if (!Number.isFinite(r) || r > markRange) return;
      const a = pose.theta + s.angleMin + k * s.angleIncrement;
      const p: [number, number] = [pose.x + r * Math.cos(a), pose.y + r * Math.sin(a)];
      const i = cellIndex(g, { x: p[0], y: p[1] });
      if (i < 0) return;
      state[i] = OCCUPIED;
      marks.set(i, [...(marks.get(i) ?? []), p]);
    });
  return { state, cleared, marks };
}

function pairs(p: readonly number[]): [number, number][] {
  const out: [number, number][] = [];
  for (let k = 0; k < p.length; k += 2) out.push([p[k]!, p[k + 1]!]);
  return out;
}

function expectLikeReference(g: PlanningGrid, scans: PlacedScan[], clearRange: number, markRange: number): void {
  const want = referenceApply(g, scans, clearRange, markRange);
  // The scene must exercise both rules.
  expect(want.cleared.size).toBeGreaterThan(50);
  expect(want.marks.size).toBeGreaterThan(20);
  const before = new Map([...g.points].map(([i, p]) => [i, [...p]]));
  applyEvidence(g, scans, { scans: 5, clearRange, markRange });
  const wrong: string[] = [];
  for (let i = 0; i < g.state.length; i++) {
    if (g.state[i] !== want.state[i]) wrong.push(`cell ${i}: state ${g.state[i]} for ${want.state[i]}`);
    const got = g.points.get(i);
    const returns = want.marks.get(i);
    // A cell not cleared keeps the points it had, and a marked one gains its returns.
    const old = want.cleared.has(i) ? [] : pairs(before.get(i) ?? []);
    if (!returns) {
      if (old.length === 0 ? got !== undefined : JSON.stringify(got) !== JSON.stringify(before.get(i))) wrong.push(`cell ${i}: points ${JSON.stringify(got)}`);
      continue;
    }
    if (!got) {
      wrong.push(`marked cell ${i} has no points`);
      continue;
    }
    // It keeps its extreme points: every return lies within their bounding box, and every kept point is a return or an old point.
    const xs = pairs(got).map((q) => q[0]);
    const ys = pairs(got).map((q) => q[1]);
    const [lx, hx, ly, hy] = [Math.min(...xs) - 1e-9, Math.max(...xs) + 1e-9, Math.min(...ys) - 1e-9, Math.max(...ys) + 1e-9];
    for (const [px, py] of returns) if (px < lx || px > hx || py < ly || py > hy) wrong.push(`cell ${i}: return ${px},${py} outside its points`);
    const known = [...returns, ...old];
    for (const [gx, gy] of pairs(got)) if (!known.some(([px, py]) => Math.abs(px - gx) < 1e-9 && Math.abs(py - gy) < 1e-9)) wrong.push(`cell ${i}: kept point ${gx},${gy} unknown`);
  }
  expect(wrong).toEqual([]);
}

describe('applyEvidence against the reference', () => {
  it('random scans from random poses over a grid of mixed free, unknown and occupied cells', () => {
    const rng = new Rng(11);
    for (let trial = 0; trial < 4; trial++) {
      const g = grid(40, 30, 0.05, UNKNOWN, -0.7, 0.35);
      for (let i = 0; i < g.state.length; i++) {
        const u = rng.uniform(0, 1);
        if (u < 0.3) g.state[i] = FREE;
        else if (u < 0.45) {
          // An occupied cell, some with measured points already.
          const cx = i % g.width;
          const cy = (i - cx) / g.width;
          if (u < 0.4) addObstaclePoint(g, g.originX + (cx + rng.uniform(0.1, 0.9)) * 0.05, g.originY + (cy + rng.uniform(0.1, 0.9)) * 0.05);
          else g.state[i] = OCCUPIED;
        }
      }
      const scans: PlacedScan[] = [];
      for (let s = 0; s < 2; s++) {
        const pose: Pose2 = { x: rng.uniform(-0.6, 1.2), y: rng.uniform(0.4, 1.8), theta: rng.uniform(-Math.PI, Math.PI) };
        const ranges: number[] = [];
        for (let k = 0; k < 72; k++) {
          const u = rng.uniform(0, 1);
          ranges.push(u < 0.05 ? NaN : u < 0.1 ? Infinity : rng.uniform(0.01, 2.5));
        }
        scans.push({ pose, scan: scan(ranges, rng.uniform(-1, 1), (2 * Math.PI) / 72) });
      }
      expectLikeReference(g, scans, trial % 2 === 0 ? 6 : 0.8, trial % 3 === 0 ? 6 : 1.2);
    }
  });
});

describe('a beam clears', () => {
  it('the cells along it up to half a cell short of its return; the return is an obstacle at the measured point', () => {
    const g = grid(20, 5, 0.1);
    applyEvidence(g, [{ pose: { x: 0.05, y: 0.25, theta: 0 }, scan: scan([1]) }]);
    // Centres 0.05 … 0.95 m: within 0.95 m (1 − 0.05) of the robot along the beam.
    for (let cx = 0; cx < 10; cx++) expect(at(g, cx, 2), `cell ${cx}`).toBe(FREE);
    expect(at(g, 10, 2)).toBe(OCCUPIED);
    for (let cx = 11; cx < 20; cx++) expect(at(g, cx, 2)).toBe(UNKNOWN);
    // The neighbouring rows' centres are a whole cell off the beam.
    for (let cx = 0; cx < 20; cx++) expect([at(g, cx, 1), at(g, cx, 3)]).toEqual([UNKNOWN, UNKNOWN]);
    const p = g.points.get(2 * 20 + 10)!;
    for (let k = 0; k < p.length; k += 2) {
      expect(p[k]).toBeCloseTo(1.05, 12);
      expect(p[k + 1]).toBeCloseTo(0.25, 12);
    }
  });

  it('a cell whose centre is exactly 0.35 cell off the beam; not one 0.36 off', () => {
    // 1 m cells; the beam along +x at y = 0.15 passes 0.35 from row 0's centres (y = 0.5).
    const g = grid(8, 2, 1);
    applyEvidence(g, [{ pose: { x: 0.5, y: 0.15, theta: 0 }, scan: scan([5.2]) }]);
    for (let cx = 0; cx < 5; cx++) expect(at(g, cx, 0), `cell ${cx}`).toBe(FREE);
    expect(at(g, 5, 0)).toBe(OCCUPIED);
    // Below the centres too: y = 0.85.
    const h = grid(8, 2, 1);
    applyEvidence(h, [{ pose: { x: 0.5, y: 0.85, theta: 0 }, scan: scan([5.2]) }]);
    for (let cx = 0; cx < 5; cx++) expect(at(h, cx, 0), `cell ${cx}`).toBe(FREE);
    const k = grid(8, 2, 1);
    applyEvidence(k, [{ pose: { x: 0.5, y: 0.14, theta: 0 }, scan: scan([5.2]) }]);
    for (let cx = 0; cx < 5; cx++) expect(at(k, cx, 0), `cell ${cx}`).toBe(UNKNOWN);
  });

  it('a cell whose centre lies exactly half a cell short of the return, not the next', () => {
    // 1 m cells, from x = 0.5: the return at 3.5 m lies at x = 4 (cell 4); clearing reaches 3 m, cell 3's centre.
    const g = grid(8, 1, 1);
    applyEvidence(g, [{ pose: { x: 0.5, y: 0.5, theta: 0 }, scan: scan([3.5]) }]);
    expect([0, 1, 2, 3, 4, 5].map((cx) => at(g, cx, 0))).toEqual([FREE, FREE, FREE, FREE, OCCUPIED, UNKNOWN]);
  });

  it("the robot's own cell even when the return is only half a cell away, if the robot is past the cell's centre", () => {
    // Clearing length 0: the own cell's centre lies 0.25 behind the robot.
    const g = grid(4, 1, 1);
    applyEvidence(g, [{ pose: { x: 0.75, y: 0.5, theta: 0 }, scan: scan([0.5]) }]);
    expect([0, 1, 2].map((cx) => at(g, cx, 0))).toEqual([FREE, OCCUPIED, UNKNOWN]);
    // A return nearer than half a cell clears nothing at all, not even the robot's own cell.
    const k = grid(4, 1, 1);
    applyEvidence(k, [{ pose: { x: 0.75, y: 0.5, theta: 0 }, scan: scan([0.3]) }]);
    expect([0, 1, 2].map((cx) => at(k, cx, 0))).toEqual([UNKNOWN, OCCUPIED, UNKNOWN]);
  });

  it('no cell behind the robot', () => {
    const g = grid(10, 1, 0.1);
    applyEvidence(g, [{ pose: { x: 0.52, y: 0.05, theta: 0 }, scan: scan([0.3]) }]);
    // Clearing 0.25 m: own cell 5 (centre 0.55), cells 6, 7 (centre 0.75 ≤ 0.52 + 0.25); the return at 0.82 is cell 8.
    expect(Array.from(g.state)).toEqual([UNKNOWN, UNKNOWN, UNKNOWN, UNKNOWN, UNKNOWN, FREE, FREE, FREE, OCCUPIED, UNKNOWN]);
  });

  it('occupied cells, dropping their measured points; a beam that returns nothing clears nothing', () => {
    const g = grid(10, 1, 0.1, OCCUPIED);
    addObstaclePoint(g, 0.33, 0.04);
    applyEvidence(g, [{ pose: { x: 0.05, y: 0.05, theta: 0 }, scan: scan([0.8, NaN, Infinity], 0, Math.PI / 2) }]);
    expect(Array.from(g.state)).toEqual([FREE, FREE, FREE, FREE, FREE, FREE, FREE, FREE, OCCUPIED, OCCUPIED]);
    expect(g.points.has(3)).toBe(false);
    expect([...g.points.keys()]).toEqual([8]);
  });

  it('up to clearRange only, while the return is still marked', () => {
    const g = grid(30, 1, 0.1);
    applyEvidence(g, [{ pose: { x: 0.05, y: 0.05, theta: 0 }, scan: scan([2.5]) }], { scans: 5, clearRange: 1, markRange: 6 });
    // Centres within 1 m: cells 0 … 10 (centre 1.05 is 1.0 m away).
    for (let cx = 0; cx <= 10; cx++) expect(at(g, cx, 0), `cell ${cx}`).toBe(FREE);
    for (let cx = 11; cx < 25; cx++) expect(at(g, cx, 0), `cell ${cx}`).toBe(UNKNOWN);
    expect(at(g, 25, 0)).toBe(OCCUPIED);
  });

  it('by default over the whole 6 m range', () => {
    const g = grid(130, 1, 0.05);
    applyEvidence(g, [{ pose: { x: 0.025, y: 0.025, theta: 0 }, scan: scan([6.2]) }]);
    // Clearing 6 m: centres up to 6.025 m (cell 120; cell 121 lies 6.05 m away). The return at 6.2 m is past markRange: not marked.
    expect(at(g, 119, 0)).toBe(FREE);
    expect(at(g, 121, 0)).toBe(UNKNOWN);
    expect(at(g, 124, 0)).toBe(UNKNOWN);
    // The defaults the docs give: a second of scans at 5 Hz, the LDS's whole 6 m range for both rules.
    expect(DEFAULT_EVIDENCE).toEqual({ scans: 5, clearRange: 6, markRange: 6 });
  });

  it('stops at the edges of the grid: never the far end of the row below or above', () => {
    // Beams leaving to the right (+x) and to the left (−x), from row 1 of a 5 × 3 grid.
    const g = grid(5, 3, 1);
    applyEvidence(g, [{ pose: { x: 3.5, y: 1.5, theta: 0 }, scan: scan([5, 5], 0, Math.PI) }]);
    // Row 1 is all cleared; rows 0 and 2 (where a wrapped index would land) untouched.
    expect(Array.from(g.state)).toEqual([...Array(5).fill(UNKNOWN), ...Array(5).fill(FREE), ...Array(5).fill(UNKNOWN)]);
    // Down and up out of the grid, in a 1-wide column: nothing outside is touched, nothing breaks.
    const h = grid(1, 3, 1);
    applyEvidence(h, [{ pose: { x: 0.5, y: 1.5, theta: Math.PI / 2 }, scan: scan([4, 4], 0, Math.PI) }]);
    expect(Array.from(h.state)).toEqual([FREE, FREE, FREE]);
  });

});

describe('returns', () => {
  it('are marked where they were measured, in the map frame: pose heading, angleMin and the beam index all turn the beam', () => {
    const g = grid(40, 40, 0.1, UNKNOWN, -2, -2);
    // Heading 90°, first beam at −90°, 30° apart: beam 3 points at world angle 90°, i.e. along +y.
    const ranges = [NaN, NaN, NaN, 1.25];
    applyEvidence(g, [{ pose: { x: 0.33, y: -0.41, theta: Math.PI / 2 }, scan: scan(ranges, -Math.PI / 2, Math.PI / 6) }]);
    const i = cellIndex(g, { x: 0.33, y: 0.84 });
    expect(g.state[i]).toBe(OCCUPIED);
    const p = g.points.get(i)!;
    expect(p[0]).toBeCloseTo(0.33, 9);
    expect(p[1]).toBeCloseTo(0.84, 9);
    // The beam cleared the column below the return.
    expect(g.state[cellIndex(g, { x: 0.33, y: 0.3 })]).toBe(FREE);
    expect(g.state[cellIndex(g, { x: 0.33, y: -0.6 })]).toBe(UNKNOWN);
    // A beam to the robot's left (world −x from heading 90° + 90°) lands left.
    const h = grid(40, 40, 0.1, UNKNOWN, -2, -2);
    applyEvidence(h, [{ pose: { x: 0.33, y: -0.41, theta: Math.PI / 2 }, scan: scan([NaN, 0.75], Math.PI / 2, Math.PI / 4) }]);
    // World angle 90° + 90° + 45° = 225°.
    const q = { x: 0.33 + 0.75 * Math.cos((5 * Math.PI) / 4), y: -0.41 + 0.75 * Math.sin((5 * Math.PI) / 4) };
    const j = cellIndex(h, q);
    expect(h.state[j]).toBe(OCCUPIED);
    expect(h.points.get(j)![0]).toBeCloseTo(q.x, 9);
    expect(h.points.get(j)![1]).toBeCloseTo(q.y, 9);
  });

  it('up to markRange inclusive', () => {
    const g = grid(40, 1, 0.1);
    // 2 and 3 are exact in float32; 2.0000002 is the next float32 after 2.
    applyEvidence(g, [{ pose: { x: 0.05, y: 0.05, theta: 0 }, scan: scan([2]) }], { scans: 5, clearRange: 6, markRange: 2 });
    expect(at(g, 20, 0)).toBe(OCCUPIED);
    const h = grid(40, 1, 0.1);
    applyEvidence(h, [{ pose: { x: 0.05, y: 0.05, theta: 0 }, scan: scan([2.0000002]) }], { scans: 5, clearRange: 6, markRange: 2 });
    // Still a beam: it clears up to half a cell short of where it ended.
    expect(at(h, 19, 0)).toBe(FREE);
    expect(at(h, 20, 0)).toBe(UNKNOWN);
    expect(h.points.size).toBe(0);
  });

  it('win over beams: a return of one scan stays an obstacle though a later scan\'s beam passes through its cell', () => {
    const g = grid(20, 1, 0.1);
    const first: PlacedScan = { pose: { x: 0.05, y: 0.05, theta: 0 }, scan: scan([0.5]) };
    const second: PlacedScan = { pose: { x: 0.05, y: 0.05, theta: 0 }, scan: scan([1.5]) };
    applyEvidence(g, [first, second]);
    expect(at(g, 5, 0)).toBe(OCCUPIED);
    expect(g.points.get(5)![0]).toBeCloseTo(0.55, 12);
    expect(at(g, 15, 0)).toBe(OCCUPIED);
    for (const cx of [0, 4, 6, 14]) expect(at(g, cx, 0)).toBe(FREE);
  });

  it('of every scan given are applied, and a return in an occupied cell joins its measured points', () => {
    const g = grid(20, 3, 0.1, FREE);
    addObstaclePoint(g, 1.02, 0.11);
    expect(g.state[20 + 10]).toBe(OCCUPIED);
    // Two scans from two poses, both returns in cell (10, 1), both beams ending short of its centre (so it is not cleared):
    // the cell keeps its extreme points, the old one lowest and leftmost, the first return highest, the second rightmost.
    applyEvidence(g, [
      { pose: { x: 0.05, y: 0.18, theta: 0 }, scan: scan([1.03]) },
      { pose: { x: 1.95, y: 0.13, theta: Math.PI }, scan: scan([0.86]) },
    ]);
    const p = pairs(g.points.get(20 + 10)!);
    // (float32 ranges: a few 1e-8 m off the decimal values.)
    expect(p.some(([x, y]) => Math.abs(x - 1.08) < 1e-6 && Math.abs(y - 0.18) < 1e-9)).toBe(true);
    expect(p.some(([x, y]) => Math.abs(x - 1.09) < 1e-6 && Math.abs(y - 0.13) < 1e-9)).toBe(true);
    expect(p.some(([x, y]) => x === 1.02 && y === 0.11)).toBe(true);
  });
});

describe('RecentScans', () => {
  it('keeps the latest `keep` scans in order, each with a copy of its pose; clear() forgets them', () => {
    const r = new RecentScans(2);
    const s = [scan([1]), scan([2]), scan([3])];
    const pose = { x: 1, y: 2, theta: 0.5 };
    r.push(pose, s[0]!);
    pose.x = 5;
    r.push(pose, s[1]!);
    expect(r.scans.map((p) => p.pose.x)).toEqual([1, 5]);
    r.push({ x: 9, y: 0, theta: 0 }, s[2]!);
    expect(r.scans.map((p) => p.scan)).toEqual([s[1], s[2]]);
    expect(r.scans.map((p) => p.pose)).toEqual([{ x: 5, y: 2, theta: 0.5 }, { x: 9, y: 0, theta: 0 }]);
    r.clear();
    expect(r.scans).toEqual([]);
    r.push(pose, s[0]!);
    expect(r.scans.length).toBe(1);
  });
});
