import { describe, expect, it } from 'vitest';
import { aStar } from '../../src/planner/a-star.js';
import { Rng } from '../../src/core/rng.js';

/**
 * An independent reference for A*: Dijkstra by exhaustive relaxation (Bellman-Ford style,
 * no heap, no heuristic) over the same 8-connected model, written from the contract in
 * a-star.ts's doc comment: an edge costs its length [cells] times the mean factor of its two
 * cells, and a diagonal move needs both orthogonal neighbours it passes to be open.
 */
function bruteForceCost(cost: Float32Array, w: number, h: number, start: number, goal: number): number {
  const dist = new Array<number>(w * h).fill(Infinity);
  if (!Number.isFinite(cost[start]!) || !Number.isFinite(cost[goal]!)) return Infinity;
  dist[start] = 0;
  const open = (x: number, y: number): boolean => x >= 0 && y >= 0 && x < w && y < h && Number.isFinite(cost[y * w + x]!);
  for (let changed = true; changed; ) {
    changed = false;
    for (let y = 0; y < h; y++)
      for (let x = 0; x < w; x++) {
        const i = y * w + x;
        if (!open(x, y) || dist[i] === Infinity) continue;
        for (const [dx, dy] of [[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1]] as const) {
          if (!open(x + dx, y + dy)) continue;
          const diagonal = dx !== 0 && dy !== 0;
          if (diagonal && !(open(x + dx, y) && open(x, y + dy))) continue;
          const j = (y + dy) * w + x + dx;
          const d = dist[i]! + (diagonal ? Math.SQRT2 : 1) * 0.5 * (cost[i]! + cost[j]!);
          if (d < dist[j]! - 1e-12) {
            dist[j] = d;
            changed = true;
          }
        }
      }
  }
  return dist[goal]!;
}

/** A random grid: factors in [1, 4) (Float32, as the planner stores them), a fraction blocked. */
function randomGrid(rng: Rng, w: number, h: number, blocked: number): Float32Array {
  const cost = new Float32Array(w * h);
  for (let i = 0; i < cost.length; i++) cost[i] = rng.chance(blocked) ? Infinity : 1 + 3 * rng.next();
  return cost;
}

/** The cost of a returned path, recomputed step by step; throws on a step A* may not take. */
function walkCost(cost: Float32Array, w: number, path: number[]): number {
  let total = 0;
  for (let k = 1; k < path.length; k++) {
    const a = path[k - 1]!;
    const b = path[k]!;
    const dx = (b % w) - (a % w);
    const dy = Math.floor(b / w) - Math.floor(a / w);
    if (Math.abs(dx) > 1 || Math.abs(dy) > 1 || (dx === 0 && dy === 0)) throw new Error(`step ${k} from ${a} to ${b} is not to a neighbour`);
    if (!Number.isFinite(cost[b]!)) throw new Error(`step ${k} enters blocked cell ${b}`);
    if (dx !== 0 && dy !== 0 && (!Number.isFinite(cost[a + dx]!) || !Number.isFinite(cost[a + dy * w]!)))
      throw new Error(`step ${k} cuts the corner of a blocked cell`);
    total += (dx !== 0 && dy !== 0 ? Math.SQRT2 : 1) * 0.5 * (cost[a]! + cost[b]!);
  }
  return total;
}

describe('aStar against a brute-force shortest path', () => {
  it('matches the exhaustive cost on random weighted grids with obstacles, and its path is legal and costs what it says', () => {
    const rng = new Rng(17);
    let found = 0;
    let none = 0;
    for (let trial = 0; trial < 150; trial++) {
      const w = rng.int(3, 15);
      const h = rng.int(3, 15);
      const cost = randomGrid(rng, w, h, [0, 0.15, 0.3, 0.4][trial % 4]!);
      const start = rng.int(0, w * h - 1);
      const goal = rng.int(0, w * h - 1);
      const res = [1, 0.05, 0.1][trial % 3]!;
      const want = bruteForceCost(cost, w, h, start, goal);
      const r = aStar(cost, w, h, start, goal, res);
      if (want === Infinity) {
        expect(r.path, `trial ${trial}`).toBeNull();
        expect(r.cost).toBe(Infinity);
        none++;
        continue;
      }
      found++;
      expect(r.path, `trial ${trial}`).not.toBeNull();
      expect(r.path![0]).toBe(start);
      expect(r.path![r.path!.length - 1]).toBe(goal);
      expect(r.cost / res, `trial ${trial}`).toBeCloseTo(want, 6);
      expect(walkCost(cost, w, r.path!), `trial ${trial}`).toBeCloseTo(want, 6);
    }
    // Both kinds of case were exercised.
    expect(found).toBeGreaterThan(60);
    expect(none).toBeGreaterThan(10);
  });
  it('does not pass a corner where only one of the two orthogonal neighbours is blocked', () => {
    // 3×2 grid: the diagonal 0 → 4 is blocked by cell 1 alone; cell 3 is open, so the legal path
    // is 0 → 3 → 4 (cost 2), not the diagonal (√2).
    for (const blockedCorner of [1, 3]) {
      const cost = new Float32Array(6).fill(1);
      cost[blockedCorner] = Infinity;
      const r = aStar(cost, 3, 2, 0, 4, 1);
      expect(r.path).toEqual([0, blockedCorner === 1 ? 3 : 1, 4]);
      expect(r.cost).toBeCloseTo(2, 9);
    }
  });
  it('charges an edge the mean of both cells, so leaving a dear cell costs as much as entering one', () => {
    // 1×3 corridor: start on a cell of factor 5, two steps through factor-1 cells: 0.5·(5+1) + 1.
    const cost = Float32Array.from([5, 1, 1]);
    expect(aStar(cost, 3, 1, 0, 2, 1).cost).toBeCloseTo(4, 9);
    expect(aStar(cost, 3, 1, 2, 0, 1).cost).toBeCloseTo(4, 9);
  });
});
