/**
 * A* at its edges (what mutation testing found unguarded, docs/testing.md): cells outside the
 * grid although inside the caller's buffer, a blocked start or goal, and the heuristic, which
 * on uniform costs is tight: a wrong one costs optimality or a search of the whole grid.
 */
import { describe, expect, it } from 'vitest';
import { aStar } from '../../src/planner/a-star.js';
import { Rng } from '../../src/core/rng.js';

/** Shortest path cost by Dijkstra without a heap (unit factors, 8-connected, no corner cutting). */
function reference(open: boolean[], w: number, h: number, start: number, goal: number): number {
  const dist = new Array<number>(w * h).fill(Infinity);
  if (!open[start] || !open[goal]) return Infinity;
  dist[start] = 0;
  const done = new Array<boolean>(w * h).fill(false);
  for (;;) {
    let best = -1;
    for (let i = 0; i < w * h; i++) if (!done[i] && dist[i]! < Infinity && (best < 0 || dist[i]! < dist[best]!)) best = i;
    if (best < 0) return dist[goal]!;
    done[best] = true;
    const x = best % w, y = Math.floor(best / w);
    for (let dy = -1; dy <= 1; dy++)
      for (let dx = -1; dx <= 1; dx++) {
        const nx = x + dx, ny = y + dy;
        if ((dx === 0 && dy === 0) || nx < 0 || ny < 0 || nx >= w || ny >= h || !open[ny * w + nx]) continue;
        if (dx !== 0 && dy !== 0 && !(open[y * w + nx] && open[ny * w + x])) continue;
        const d = dist[best]! + (dx !== 0 && dy !== 0 ? Math.SQRT2 : 1);
        if (d < dist[ny * w + nx]! - 1e-12) dist[ny * w + nx] = d;
      }
  }
}

describe('aStar at its edges', () => {
  it('a start or goal outside the grid has no path, even where the cost buffer is longer than the grid', () => {
    // A 5 × 4 grid in a reused buffer of 40 open cells: cells 20–39 are not part of it.
    const cost = new Float32Array(40).fill(1);
    for (const [start, goal] of [
      [-1, 3],
      [3, -1],
      [20, 3],
      [3, 20],
      [27, 3],
      [3, 39],
    ] as const) {
      const r = aStar(cost, 5, 4, start, goal);
      expect(r.path, `${start} → ${goal}`).toBeNull();
      expect(r.cost).toBe(Infinity);
      expect(r.expanded).toBe(0);
    }
    // The last cells of the grid itself are fine.
    expect(aStar(cost, 5, 4, 19, 0).path).not.toBeNull();
  });

  it('a blocked start or goal has no path and costs no search', () => {
    const cost = new Float32Array(30).fill(1);
    for (const blocked of ['start', 'goal', 'both'] as const) {
      const c = cost.slice();
      if (blocked !== 'goal') c[0] = Infinity;
      if (blocked !== 'start') c[29] = Infinity;
      const r = aStar(c, 6, 5, 0, 29);
      expect(r.path, blocked).toBeNull();
      expect(r.cost).toBe(Infinity);
      expect(r.expanded).toBe(0);
    }
  });

  it('on uniform costs the path is optimal on wide, tall and random grids (the heuristic never overestimates)', () => {
    const rng = new Rng(5);
    for (let trial = 0; trial < 120; trial++) {
      const w = [1, 2, 7, 23, 40][trial % 5]!;
      const h = [31, 9, 2, 12, 1][(trial >> 1) % 5]!;
      const open = Array.from({ length: w * h }, () => !rng.chance(trial % 3 === 0 ? 0 : 0.25));
      const cost = Float32Array.from(open, (o) => (o ? 1 : Infinity));
      const start = rng.int(0, w * h - 1);
      const goal = rng.int(0, w * h - 1);
      const want = reference(open, w, h, start, goal);
      const r = aStar(cost, w, h, start, goal);
      if (want === Infinity) expect(r.path, `trial ${trial}`).toBeNull();
      else expect(r.cost, `trial ${trial} (${w}×${h}, ${start} → ${goal})`).toBeCloseTo(want, 9);
    }
  });

  it('on an open floor it expands a small share of it (the heuristic guides it; without, all 2,400 cells)', () => {
    const w = 60, h = 40;
    const cost = new Float32Array(w * h).fill(1);
    for (const [sx, sy, gx, gy] of [
      [2, 3, 55, 30],
      [50, 35, 5, 8],
      [10, 20, 50, 22],
      [30, 2, 33, 37],
    ] as const) {
      const r = aStar(cost, w, h, sy * w + sx, gy * w + gx);
      expect(r.path).not.toBeNull();
      // Ties of the octile distance widen the search to a band about the way (86–188 cells here).
      expect(r.expanded, `(${sx}, ${sy}) → (${gx}, ${gy})`).toBeLessThan((w * h) / 6);
    }
  });
});
