import { describe, expect, it } from 'vitest';
import { Rng } from '../../../src/core/rng.js';
import { BNB_DEPTH, branchAndBound, Precomputation, prepareSearch, searchPrepared } from '../../../src/slam/grid/branch-and-bound.js';
import { BYTE_TO_MATCH_PROB, type FrozenGrid } from '../../../src/slam/grid/frozen-grid.js';
import type { Pose2 } from '../../../src/core/pose.js';

const RES = 0.05;

/** The lattice branch and bound searches (same angular step rule), scored pose by pose. */
function exhaustive(f: FrozenGrid, pts: Float64Array, center: Pose2, window: { linear: number; angular: number }): number {
  const n = pts.length / 2;
  let maxR = 0;
  for (let k = 0; k < n; k++) maxR = Math.max(maxR, Math.hypot(pts[2 * k]!, pts[2 * k + 1]!));
  maxR = Math.min(maxR, 8);
  const dTheta = maxR > RES ? Math.acos(1 - (RES * RES) / (2 * maxR * maxR)) : window.angular;
  const nAng = Math.ceil(window.angular / dTheta);
  const w = Math.ceil(window.linear / RES);
  let best = 0;
  for (let a = -nAng; a <= nAng; a++) {
    const th = center.theta + a * dTheta;
    const c = Math.cos(th), s = Math.sin(th);
    const cx: number[] = [], cy: number[] = [];
    for (let k = 0; k < n; k++) {
      cx.push(Math.floor((center.x + c * pts[2 * k]! - s * pts[2 * k + 1]! - f.originX) / RES));
      cy.push(Math.floor((center.y + s * pts[2 * k]! + c * pts[2 * k + 1]! - f.originY) / RES));
    }
    for (let oy = -w; oy <= w; oy++) {
      for (let ox = -w; ox <= w; ox++) {
        let sum = 0;
        for (let k = 0; k < n; k++) {
          const x = cx[k]! + ox, y = cy[k]! + oy;
          if (x < 0 || y < 0 || x >= f.width || y >= f.height) continue;
          const v = f.data[y * f.width + x]!;
          sum += v === 0 ? 0 : Math.round(BYTE_TO_MATCH_PROB[v]! * 255);
        }
        best = Math.max(best, sum / (255 * n));
      }
    }
  }
  return best;
}

describe('branchAndBound', () => {
  it('returns the best score an exhaustive search of its lattice finds, with points on, beyond and across the grid edges', () => {
    const rng = new Rng(11);
    let nonZero = 0;
    for (let t = 0; t < 60; t++) {
      // From t = 40 on: grids smaller than the window, so the best poses put points off every edge.
      const small = t >= 40;
      const width = small ? 6 + Math.floor(rng.uniform() * 20) : 30 + Math.floor(rng.uniform() * 70);
      const height = small ? 6 + Math.floor(rng.uniform() * 20) : 30 + Math.floor(rng.uniform() * 70);
      const data = new Uint8Array(width * height);
      for (let i = 0; i < data.length; i++) data[i] = rng.uniform() < 0.3 ? 0 : 1 + Math.floor(rng.uniform() * 254);
      const f: FrozenGrid = { width, height, originX: -1.3, originY: 0.7, resolution: RES, data };
      const n = 4 + Math.floor(rng.uniform() * 25);
      const pts = new Float64Array(2 * n);
      // Every third case has points far beyond the grid (up to 12 m); the window sometimes reaches past every edge.
      for (let k = 0; k < n; k++) {
        const r = 0.2 + rng.uniform() * (small ? 0.8 : t % 3 === 0 ? 12 : 3), a = rng.uniform() * 2 * Math.PI;
        pts[2 * k] = r * Math.cos(a);
        pts[2 * k + 1] = r * Math.sin(a);
      }
      const center = { x: f.originX + (width * RES) / 2, y: f.originY + (height * RES) / 2, theta: rng.uniform() * 6 - 3 };
      const window = { linear: 0.1 + rng.uniform() * (t % 2 ? 2.5 : 0.6), angular: [0, 0.05, 0.4, Math.PI][t % 4]! };
      const hit = branchAndBound(new Precomputation(f), pts, center, { window, minScore: 0 });
      const truth = exhaustive(f, pts, center, window);
      // Nothing beats a minimum of 0 only when no pose puts a point on a seen cell.
      if (truth === 0) expect(hit, `case ${t}`).toBeNull();
      else expect(hit?.score, `case ${t}`).toBeCloseTo(truth, 12);
      nonZero += truth > 0 ? 1 : 0;
    }
    expect(nonZero).toBeGreaterThan(45);
  });

  it('a disc left out prunes whole blocks inside it and finds what leaving out its leaves one by one finds', () => {
    const rng = new Rng(13);
    let found = 0;
    for (let t = 0; t < 30; t++) {
      const width = 30 + Math.floor(rng.uniform() * 60), height = 30 + Math.floor(rng.uniform() * 60);
      const data = new Uint8Array(width * height);
      for (let i = 0; i < data.length; i++) data[i] = rng.uniform() < 0.4 ? 0 : 1 + Math.floor(rng.uniform() * 254);
      const f: FrozenGrid = { width, height, originX: -0.7, originY: 1.3, resolution: RES, data };
      const pts = new Float64Array(30);
      for (let k = 0; k < 15; k++) {
        const r = 0.2 + rng.uniform() * 3, a = rng.uniform() * 2 * Math.PI;
        pts[2 * k] = r * Math.cos(a);
        pts[2 * k + 1] = r * Math.sin(a);
      }
      const pc = new Precomputation(f);
      const center = { x: f.originX + (width * RES) / 2, y: f.originY + (height * RES) / 2, theta: rng.uniform() * 6 - 3 };
      const window = { linear: 0.3 + rng.uniform() * 1.5, angular: [0.1, 0.5, Math.PI][t % 3]! };
      const first = branchAndBound(pc, pts, center, { window, minScore: 0 })!;
      const disc = { x: first.pose.x, y: first.pose.y, r: 0.2 + rng.uniform() * 0.6 };
      const minScore = first.score * 0.8;
      const byLeaf = branchAndBound(pc, pts, center, { window, minScore, exclude: (x, y) => Math.hypot(x - disc.x, y - disc.y) < disc.r });
      const byDisc = branchAndBound(pc, pts, center, { window, minScore, excludeDisc: disc });
      expect(byDisc?.score, `case ${t}`).toBe(byLeaf?.score);
      // One prepared search serves all three, as a closure check's rival searches reuse its first: the same answers.
      const prepared = prepareSearch(pc, pts, center, window)!;
      expect(searchPrepared(prepared, { minScore: 0 })).toEqual(first);
      expect(searchPrepared(prepared, { minScore, excludeDisc: disc })).toEqual(byDisc);
      expect(searchPrepared(prepared, { minScore, exclude: (x, y) => Math.hypot(x - disc.x, y - disc.y) < disc.r })).toEqual(byLeaf);
      if (byDisc) expect(Math.hypot(byDisc.pose.x - disc.x, byDisc.pose.y - disc.y)).toBeGreaterThanOrEqual(disc.r);
      found += byDisc ? 1 : 0;
    }
    expect(found).toBeGreaterThan(10);
  });

  it('returns nothing when no pose beats the minimum score, and a pose scoring what it says otherwise', () => {
    const width = 40, height = 40;
    const data = new Uint8Array(width * height);
    // One wall along x = 20 cells; the points lie on a line 0.5 m ahead of the robot.
    for (let y = 0; y < height; y++) data[y * width + 20] = 255;
    const f: FrozenGrid = { width, height, originX: 0, originY: 0, resolution: RES, data };
    const pts = new Float64Array(20);
    for (let k = 0; k < 10; k++) {
      pts[2 * k] = 0.5;
      pts[2 * k + 1] = -0.25 + k * 0.05;
    }
    const pc = new Precomputation(f);
    const center = { x: 0.45, y: 1, theta: 0 };
    const window = { linear: 0.3, angular: 0.1 };
    const hit = branchAndBound(pc, pts, center, { window, minScore: 0.5 })!;
    expect(hit.score).toBeCloseTo(Math.round(BYTE_TO_MATCH_PROB[255]! * 255) / 255, 9);
    // The wall is 1.0 m from the origin: the points must land in its cells.
    expect(Math.floor((hit.pose.x + 0.5 * Math.cos(hit.pose.theta)) / RES)).toBe(20);
    expect(branchAndBound(pc, pts, center, { window, minScore: hit.score })).toBeNull();
    // A pose excluded is skipped: the next best lies elsewhere (off the wall, scoring less).
    const other = branchAndBound(pc, pts, center, { window, minScore: 0, exclude: (x) => Math.abs(x - hit.pose.x) < 0.2 });
    expect(other === null || other.score < hit.score).toBe(true);
  });
});

describe('Precomputation', () => {
  it('holds at every cell of every level the largest base value of the block starting there, for every row length', () => {
    const rng = new Rng(5);
    const pad = (1 << (BNB_DEPTH - 1)) - 1;
    // Widths 1..13 cover every row length modulo the four cells built at once; values past 127 test the top bit.
    for (let width = 1; width <= 13; width++) {
      const height = 1 + Math.floor(rng.uniform() * 9);
      const data = new Uint8Array(width * height);
      for (let i = 0; i < data.length; i++) data[i] = rng.uniform() < 0.2 ? 0 : 1 + Math.floor(rng.uniform() * 255);
      const pc = new Precomputation({ width, height, originX: 0, originY: 0, resolution: RES, data });
      const base = (x: number, y: number): number => {
        if (x < 0 || y < 0 || x >= width || y >= height) return 0;
        const v = data[y * width + x]!;
        return v === 0 ? 0 : Math.round(BYTE_TO_MATCH_PROB[v]! * 255);
      };
      let wrong = 0;
      for (let h = 0; h < BNB_DEPTH; h++) {
        const size = 1 << h;
        for (let y = -pad; y < height; y++) {
          for (let x = -pad; x < width; x++) {
            let m = 0;
            for (let dy = 0; dy < size; dy++) for (let dx = 0; dx < size; dx++) m = Math.max(m, base(x + dx, y + dy));
            if (pc.levels[h]![(y + pad) * pc.stride + x + pad] !== m) wrong++;
          }
        }
      }
      expect(wrong, `width ${width}, height ${height}`).toBe(0);
    }
  });
});
