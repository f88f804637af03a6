import { describe, expect, it } from 'vitest';
import { MinHeap } from '../../src/core/heap.js';
import { Rng } from '../../src/core/rng.js';

describe('MinHeap', () => {
  it('pops keys in ascending order through growth, interleaved pushes and duplicates', () => {
    const rng = new Rng(3);
    const heap = new MinHeap(2);
    const held: { item: number; key: number }[] = [];
    const popped: number[] = [];
    for (let step = 0; step < 5000; step++) {
      if (heap.size === 0 || rng.uniform() < 0.6) {
        // Few distinct keys: duplicates are common, as in grid searches.
        const key = Math.floor(rng.uniform(0, 50)) / 4;
        const item = Math.floor(rng.uniform(0, 1000));
        heap.push(item, key);
        held.push({ item, key });
      } else {
        const key = heap.topKey();
        const item = heap.pop();
        const min = Math.min(...held.map((h) => h.key));
        expect(key).toBe(min);
        const i = held.findIndex((h) => h.key === key && h.item === item);
        expect(i).toBeGreaterThanOrEqual(0);
        held.splice(i, 1);
        popped.push(key);
      }
      expect(heap.size).toBe(held.length);
    }
    expect(popped.length).toBeGreaterThan(1000);
  });

  it('drains fully sorted, and clear() empties it for reuse', () => {
    const heap = new MinHeap();
    const keys = [5, 3, 8, 1, 9, 2, 7, 3, 0.5, 6];
    keys.forEach((k, i) => heap.push(i, k));
    const out: number[] = [];
    while (heap.size > 0) out.push(keys[heap.pop()]!);
    expect(out).toEqual([...keys].sort((a, b) => a - b));
    heap.push(1, 4);
    heap.clear();
    expect(heap.size).toBe(0);
    heap.push(7, 2);
    expect(heap.topKey()).toBe(2);
    expect(heap.pop()).toBe(7);
  });
});
