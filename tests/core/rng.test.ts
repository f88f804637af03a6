import { describe, expect, it } from 'vitest';
import { Rng } from '../../src/core/rng.js';

describe('Rng', () => {
  it('replays exactly from the same seed and differs across seeds', () => {
    const a = new Rng(42);
    const b = new Rng(42);
    const c = new Rng(43);
    const sa = Array.from({ length: 100 }, () => a.next());
    const sb = Array.from({ length: 100 }, () => b.next());
    const sc = Array.from({ length: 100 }, () => c.next());
    expect(sa).toEqual(sb);
    expect(sa).not.toEqual(sc);
  });
  it('draws uniform and gaussian numbers with the right moments', () => {
    const r = new Rng(7);
    const n = 200_000;
    let su = 0, su2 = 0, sg = 0, sg2 = 0;
    for (let i = 0; i < n; i++) {
      const u = r.uniform(-1, 1);
      su += u; su2 += u * u;
      const g = r.gaussian(2, 0.5);
      sg += g; sg2 += g * g;
    }
    expect(su / n).toBeCloseTo(0, 2);
    expect(su2 / n).toBeCloseTo(1 / 3, 2); // var of U(-1, 1)
    expect(sg / n).toBeCloseTo(2, 2);
    expect(Math.sqrt(sg2 / n - (sg / n) ** 2)).toBeCloseTo(0.5, 2);
  });
  it('int covers its inclusive range', () => {
    const r = new Rng(1);
    const seen = new Set<number>();
    for (let i = 0; i < 1000; i++) seen.add(r.int(3, 6));
    expect([...seen].sort()).toEqual([3, 4, 5, 6]);
  });
});
