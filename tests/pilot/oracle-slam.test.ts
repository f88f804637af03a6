// OracleSlam: the planners' "perfect localisation" double. What a test or benchmark relies on:
// it reports exactly the pose it is handed, and its map is each scan traced from that pose —
// free along each beam up to two cells short of the return, the return occupied, everything
// else unknown, evidence summed and clamped, the grid grown over what the scans reached within
// its bounds and on their lattice. Beams here run along the axes and the diagonal, where the
// traced cells are unambiguous.
import { describe, expect, it } from 'vitest';
import type { Pose2 } from '../../src/core/pose.js';
import type { OccupancyGrid, Scan } from '../../src/core/types.js';
import { OracleSlam } from '../../src/pilot/oracle-slam.js';

const RES = 0.05;
const FREE_ONCE = Math.round(100 / (1 + Math.exp(0.4))); // 40
const HIT_ONCE = Math.round(100 / (1 + Math.exp(-0.9))); // 71

/** Beams every 45° from −90°: south 1.5 m, east 3 m, north-east √2 m, north 2 m, west 2.5 m; the others no return. */
function star(stamp = 0): Scan {
  const r = [1.5, NaN, 3, Math.SQRT2, 2, NaN, 2.5, NaN];
  return { stamp, angleMin: -Math.PI / 2, angleIncrement: Math.PI / 4, rangeMin: 0.1, rangeMax: 6, ranges: Float32Array.from(r) };
}

function oracle(poses: Pose2[], bounds = 5): { slam: OracleSlam; step: () => void } {
  let k = 0;
  const slam = new OracleSlam(() => poses[Math.min(k, poses.length - 1)]!, { minX: -bounds, minY: -bounds, maxX: bounds, maxY: bounds, resolution: RES });
  return { slam, step: () => void (slam.update(star(k * 0.2), { stamp: k * 0.2, pose: { x: 0, y: 0, theta: 0 } }), k++) };
}

/** The cell value at bounds-lattice index (ix, iy) counted from the bounds' corner (−bounds, −bounds). */
function at(g: OccupancyGrid, ix: number, iy: number, bounds = 5): number | undefined {
  const x = ix - Math.round((g.originX + bounds) / RES);
  const y = iy - Math.round((g.originY + bounds) / RES);
  if (x < 0 || y < 0 || x >= g.width || y >= g.height) return undefined;
  return g.data[y * g.width + x];
}

// The robot at (0.012, 0.013): lattice cell (100, 100), away from every cell edge.
const P0: Pose2 = { x: 0.012, y: 0.013, theta: 0 };

describe('OracleSlam', () => {
  it('reports the pose it is handed, every pose in its trajectory, and a new map version per scan', () => {
    const poses = [P0, { x: 0.5, y: -0.2, theta: 0.3 }, { x: 1, y: 0.4, theta: -2 }];
    const { slam, step } = oracle(poses);
    const v0 = slam.map.version;
    for (let i = 0; i < 3; i++) step();
    expect(slam.pose()).toEqual(poses[2]);
    expect(slam.trajectory()).toEqual(poses);
    expect(slam.map.version).toBe(v0 + 3);
    expect(slam.map.lines()).toEqual([]);
    // Copies: changing what it returned changes nothing inside.
    slam.trajectory()[0]!.x = 99;
    slam.pose().x = 99;
    expect(slam.trajectory()[0]).toEqual(poses[0]);
    expect(slam.pose()).toEqual(poses[2]);
    const u = slam.update(star(1), { stamp: 1, pose: { x: 0, y: 0, theta: 0 } });
    expect(u.pose).toEqual(poses[2]);
    expect(u.info.corrected).toBe(true);
    // It says what it is, in the engine list and in each update's note.
    expect(slam.name).toBe('oracle');
    expect(u.info.note).toMatch(/oracle.*true pose/);
  });

  it('traces each beam: free up to two cells short of the return, the return occupied, the rest unknown', () => {
    const { slam, step } = oracle([P0]);
    step();
    const g = slam.map.grid();
    // East, 3 m: return in cell 160; 100..157 free, 158 and 159 left alone.
    for (let x = 101; x <= 157; x++) expect(at(g, x, 100), `east ${x}`).toBe(FREE_ONCE);
    expect(at(g, 158, 100)).toBe(-1);
    expect(at(g, 159, 100)).toBe(-1);
    expect(at(g, 160, 100)).toBe(HIT_ONCE);
    expect(at(g, 161, 100)).toBe(-1);
    // North, 2 m: return in row 140.
    for (let y = 101; y <= 137; y++) expect(at(g, 100, y), `north ${y}`).toBe(FREE_ONCE);
    expect([at(g, 100, 138), at(g, 100, 139), at(g, 100, 140)]).toEqual([-1, -1, HIT_ONCE]);
    // West, 2.5 m: return in cell 50; south, 1.5 m: return in row 70.
    for (let x = 53; x <= 99; x++) expect(at(g, x, 100), `west ${x}`).toBe(FREE_ONCE);
    expect([at(g, 52, 100), at(g, 51, 100), at(g, 50, 100)]).toEqual([-1, -1, HIT_ONCE]);
    for (let y = 73; y <= 99; y++) expect(at(g, 100, y), `south ${y}`).toBe(FREE_ONCE);
    expect([at(g, 100, 72), at(g, 100, 71), at(g, 100, 70)]).toEqual([-1, -1, HIT_ONCE]);
    // North-east, √2 m: the diagonal cells, none beside them.
    for (let i = 1; i <= 17; i++) {
      expect(at(g, 100 + i, 100 + i), `diagonal ${i}`).toBe(FREE_ONCE);
      expect(at(g, 101 + i, 100 + i)).toBe(-1);
    }
    expect([at(g, 118, 118), at(g, 119, 119), at(g, 120, 120)]).toEqual([-1, -1, HIT_ONCE]);
    // Off every beam: unknown.
    expect(at(g, 130, 110)).toBe(-1);
    expect(at(g, 80, 90)).toBe(-1);
  });

  it('sums evidence over scans and clamps it (log-odds within ±4)', () => {
    const occ = (l: number): number => Math.round(100 / (1 + Math.exp(-l)));
    const { slam, step } = oracle([P0]);
    for (let k = 1; k <= 11; k++) {
      step();
      const g = slam.map.grid();
      expect(at(g, 160, 100), `hit after ${k}`).toBe(occ(Math.min(4, 0.9 * k)));
      expect(at(g, 130, 100), `free after ${k}`).toBe(occ(Math.max(-4, -0.4 * k)));
    }
    // Clamped: 11 scans leave the free cell at σ(−4), not σ(−4.4).
    expect(at(slam.map.grid(), 130, 100)).toBe(2);
  });

  it('grows the grid over what later scans reach, keeping what it had, on the bounds\' lattice', () => {
    const far: Pose2 = { x: 20.012, y: 0.013, theta: 0 };
    let k = 0;
    const poses = [P0, far];
    const slam = new OracleSlam(() => poses[k]!, { minX: -50, minY: -50, maxX: 50, maxY: 50, resolution: RES });
    slam.update(star(0), { stamp: 0, pose: P0 });
    const g1 = slam.map.grid();
    // Only around what was seen (returns within 3 m, grown by 8 m), not the 100 m bounds.
    expect(g1.width * RES).toBeLessThan(25);
    expect(g1.height * RES).toBeLessThan(25);
    expect(at(g1, 1060, 1000, 50)).toBe(HIT_ONCE); // the east return, lattice cell 1060
    k = 1;
    slam.update(star(0.2), { stamp: 0.2, pose: far });
    const g2 = slam.map.grid();
    expect(g2.width).toBeGreaterThan(g1.width);
    for (const g of [g1, g2]) {
      expect(((g.originX + 50) / RES) % 1).toBeCloseTo(0, 6);
      expect(((g.originY + 50) / RES) % 1).toBeCloseTo(0, 6);
    }
    // The first scan's cells are where they were, the second's where it saw them.
    expect(at(g2, 1060, 1000, 50)).toBe(HIT_ONCE);
    expect(at(g2, 1030, 1000, 50)).toBe(FREE_ONCE);
    expect(at(g2, 1460, 1000, 50)).toBe(HIT_ONCE); // 20 m + 3 m east
    expect(at(g2, 1400 + 40, 1000, 50)).toBe(FREE_ONCE);
    // Cells between the two places that neither scan reached stay unknown.
    expect(at(g2, 1250, 1020, 50)).toBe(-1);
    // Grown south-west too (the old cells shift within the new grid), then seen again from the
    // start: the evidence kept through both moves adds up.
    poses.push({ x: -20.012, y: -20.013, theta: 0 });
    k = 2;
    slam.update(star(0.4), { stamp: 0.4, pose: poses[2]! });
    const g3 = slam.map.grid();
    expect(g3.originX).toBeLessThan(g2.originX);
    expect(g3.originY).toBeLessThan(g2.originY);
    expect(at(g3, 1060, 1000, 50)).toBe(HIT_ONCE);
    expect(at(g3, 1460, 1000, 50)).toBe(HIT_ONCE);
    k = 0;
    slam.update(star(0.6), { stamp: 0.6, pose: P0 });
    expect(at(slam.map.grid(), 1060, 1000, 50)).toBe(Math.round(100 / (1 + Math.exp(-1.8))));
    expect(at(slam.map.grid(), 1030, 1000, 50)).toBe(Math.round(100 / (1 + Math.exp(0.8))));
  });

  it('grows toward each side alone, keeping its cells where they were', () => {
    for (const [dx, dy] of [[-20, 0], [0, 20], [0, -20], [20, 0]] as const) {
      let k = 0;
      const poses: Pose2[] = [P0, { x: P0.x + dx, y: P0.y + dy, theta: 0 }];
      const slam = new OracleSlam(() => poses[k]!, { minX: -50, minY: -50, maxX: 50, maxY: 50, resolution: RES });
      slam.update(star(0), { stamp: 0, pose: P0 });
      const before = slam.map.grid();
      k = 1;
      slam.update(star(0.2), { stamp: 0.2, pose: poses[1]! });
      const g = slam.map.grid();
      expect(g.width * g.height, `toward ${dx}, ${dy}`).toBeGreaterThan(before.width * before.height);
      // The start's east return and the new place's east return, each where it was seen.
      expect(at(g, 1060, 1000, 50), `toward ${dx}, ${dy}`).toBe(HIT_ONCE);
      expect(at(g, 1060 + dx * 20, 1000 + dy * 20, 50), `toward ${dx}, ${dy}`).toBe(HIT_ONCE);
      expect(at(g, 1030 + dx * 20, 1000 + dy * 20, 50), `toward ${dx}, ${dy}`).toBe(FREE_ONCE);
    }
  });

  it('holds a return farther than its growth margin', () => {
    const slam = new OracleSlam(() => P0, { minX: -50, minY: -50, maxX: 50, maxY: 50, resolution: RES });
    // One beam each way along x, 12 m and 15 m: beyond the 8 m the grid grows by around the robot.
    slam.update({ stamp: 0, angleMin: 0, angleIncrement: Math.PI, rangeMin: 0.1, rangeMax: 20, ranges: Float32Array.from([12, 15]) }, { stamp: 0, pose: P0 });
    const g = slam.map.grid();
    expect(at(g, 1240, 1000, 50)).toBe(HIT_ONCE); // 12.012 m east
    expect(at(g, 700, 1000, 50)).toBe(HIT_ONCE); // 14.988 m west
    slam.update({ stamp: 0.2, angleMin: Math.PI / 2, angleIncrement: Math.PI, rangeMin: 0.1, rangeMax: 20, ranges: Float32Array.from([11, 13]) }, { stamp: 0.2, pose: P0 });
    const h = slam.map.grid();
    expect(at(h, 1000, 1220, 50)).toBe(HIT_ONCE); // 11.013 m north
    expect(at(h, 1000, 740, 50)).toBe(HIT_ONCE); // 12.987 m south
  });

  it('never grows past its bounds: returns beyond them are dropped, the beams up to them still trace', () => {
    // Bounds of ±1 m: the east return at 3 m lies outside.
    const { slam, step } = oracle([P0], 1);
    step();
    const g = slam.map.grid();
    expect(g.originX).toBeGreaterThanOrEqual(-1 - 1e-9);
    expect(g.originY).toBeGreaterThanOrEqual(-1 - 1e-9);
    expect(g.originX + g.width * RES).toBeLessThanOrEqual(1 + 1e-9);
    expect(g.originY + g.height * RES).toBeLessThanOrEqual(1 + 1e-9);
    expect(g.width).toBe(40);
    expect(g.height).toBe(40);
    // Lattice cell 20 is the robot's (bounds corner −1 m); the east beam is free to the edge.
    for (let x = 21; x < 40; x++) expect(at(g, x, 20, 1), `east ${x}`).toBe(FREE_ONCE);
    // West and south to the first column and row; nothing spills past the east edge into the next row.
    expect(at(g, 0, 20, 1)).toBe(FREE_ONCE);
    expect(at(g, 20, 0, 1)).toBe(FREE_ONCE);
    expect(at(g, 0, 21, 1)).toBe(-1);
    let hits = 0;
    for (const v of g.data) if (v > 50) hits++;
    expect(hits).toBe(0);
  });
});
