import { describe, expect, it } from 'vitest';
import { DEFAULT_LIDAR_NOISE } from '../../../src/core/params.js';
import { Rng } from '../../../src/core/rng.js';
import { createSlam, sensorNoiseOptions } from '../../../src/slam/index.js';
import type { Scan } from '../../../src/core/types.js';
import { insertScan } from '../../../src/slam/grid/insert-scan.js';
import { DEFAULT_GRID_SLAM_PARAMS } from '../../../src/slam/grid/params.js';
import { ProbabilityGrid } from '../../../src/slam/grid/probability-grid.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';

/** A straight wall across x = WALL (the middle of a cell column), seen square on, 360 beams. */
const WALL = 20.025;

function wallScan(rng: Rng, x: number, noiseShare: number): Scan {
  const n = 360;
  const ranges = new Float32Array(n);
  for (let i = 0; i < n; i++) {
    const a = -Math.PI + (i * 2 * Math.PI) / n;
    const c = Math.cos(a);
    const r = (WALL - x) / c;
    ranges[i] = c > 0.05 && r < 40 ? Math.round((r + rng.gaussian(0, noiseShare * r + 0.002)) * 1000) / 1000 : NaN;
  }
  return { stamp: 0, angleMin: -Math.PI, angleIncrement: (2 * Math.PI) / n, rangeMin: 0.05, rangeMax: 40, ranges };
}

/** Where the wall's ridge lies in the grid: the probability-weighted mean x of the cells above half its height, minus the wall's x. */
function ridgeOffset(d: number, params: typeof DEFAULT_GRID_SLAM_PARAMS, noiseShare = 0.01): number {
  const rng = new Rng(7);
  const g = new ProbabilityGrid(params.resolution);
  for (let k = 1; k <= 60; k++) {
    const pose = { x: WALL - d + rng.uniform(-0.1, 0.1), y: rng.uniform(-0.1, 0.1), theta: 0 };
    const prep = prepareScan(wallScan(rng, pose.x, noiseShare), params.maxRange, params.clearDistance, params.matchPoints);
    insertScan(g, pose, prep.hits, prep.clears, k, params);
  }
  const res = g.resolution;
  let peak = 0;
  const cells: { x: number; p: number }[] = [];
  for (let ix = Math.floor((WALL - 0.6 - g.originX) / res); ix <= Math.floor((WALL + 0.6 - g.originX) / res); ix++) {
    let p = 0;
    for (const y of [-1, -0.5, 0, 0.5, 1]) p += g.prob[Math.floor((y - g.originY) / res) * g.width + ix]! / 5;
    cells.push({ x: g.originX + (ix + 0.5) * res, p });
    peak = Math.max(peak, p);
  }
  const ridge = cells.filter((c) => c.p > 0.5 + (peak - 0.5) / 2);
  const w = ridge.reduce((a, c) => a + (c.p - 0.5), 0);
  return ridge.reduce((a, c) => a + c.x * (c.p - 0.5), 0) / w - WALL;
}


describe('GridSlam insertion: a wall seen from afar lands where it is', () => {
  // The LDS's model (1 % + 2 mm) as sensorNoiseOptions gives it; the default is none.
  const lds = { ...DEFAULT_GRID_SLAM_PARAMS, rangeNoiseShare: 0.01, rangeNoiseMin: 0.002 };
  const none = { ...DEFAULT_GRID_SLAM_PARAMS, rangeNoiseShare: 0, rangeNoiseMin: 0 };

  it('1 % range noise from 12–14 m: the ridge within 4 cm of the wall, and well nearer than when every cell before a return counts free (0.038 against 0.069 m at 12 m, 0.038 against 0.105 m at 14 m)', () => {
    for (const d of [12, 14]) {
      const off = ridgeOffset(d, lds);
      expect(Math.abs(off), `${d} m`).toBeLessThan(0.04);
      expect(Math.abs(off), `${d} m`).toBeLessThan(0.6 * ridgeOffset(d, none));
    }
  });

  it('without a noise model the free-space update eats the near side of a far wall', () => {
    expect(ridgeOffset(14, none)).toBeGreaterThan(0.08);
  });

  it('a wall seen up close stays in place either way', () => {
    expect(Math.abs(ridgeOffset(2, lds))).toBeLessThan(0.01);
    expect(Math.abs(ridgeOffset(2, none))).toBeLessThan(0.01);
  });
});

describe('sensorNoiseOptions: GridSlam told the laser noise the scene simulates', () => {
  it('realistic noise gives its σ, seed noise its uniform spread as σ, an ideal laser and SeedSlam nothing', () => {
    expect(sensorNoiseOptions('grid', DEFAULT_LIDAR_NOISE)).toEqual({ rangeNoiseShare: 0.01, rangeNoiseMin: 0.002 });
    expect(sensorNoiseOptions('grid', { ...DEFAULT_LIDAR_NOISE, model: 'seed', f: 0.03 }).rangeNoiseShare).toBeCloseTo(0.03 / Math.sqrt(3), 12);
    expect(sensorNoiseOptions('grid', { ...DEFAULT_LIDAR_NOISE, model: 'none' })).toEqual({});
    expect(sensorNoiseOptions('seed', DEFAULT_LIDAR_NOISE)).toEqual({});
  });

  it('the engine accepts them, up to the noisiest laser a scene file may describe (100 %, 1 m)', () => {
    expect(() => createSlam('grid', sensorNoiseOptions('grid', DEFAULT_LIDAR_NOISE))).not.toThrow();
    expect(() => createSlam('grid', sensorNoiseOptions('grid', { ...DEFAULT_LIDAR_NOISE, sigmaRel: 1, sigmaMin: 1 }))).not.toThrow();
    expect(() => createSlam('grid', sensorNoiseOptions('grid', { ...DEFAULT_LIDAR_NOISE, model: 'seed', f: 1 }))).not.toThrow();
    expect(() => createSlam('grid', { rangeNoiseShare: -1 })).toThrow(/rangeNoiseShare/);
  });
});
