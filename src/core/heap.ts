/**
 * Binary min-heap of (item, key) pairs on typed arrays: items are non-negative integers
 * (cell or node indices), keys float64. Made for Dijkstra and A* with lazy deletion: an item
 * whose key drops is pushed again, and the stale copy is skipped by the caller when popped.
 * No allocation per operation; the arrays double when full.
 *
 * Equal keys pop in an order fixed by the push sequence alone, so a search that pushes the same
 * pairs in the same order always expands the same way.
 */

/** Smallest storage a heap starts with (pairs). */
const MIN_CAPACITY = 16;

export class MinHeap {
  private items: Int32Array;
  private keys: Float64Array;
  /** Pairs held (stale copies included). */
  size = 0;

  constructor(initialCapacity = MIN_CAPACITY) {
    const n = Math.max(MIN_CAPACITY, initialCapacity);
    this.items = new Int32Array(n);
    this.keys = new Float64Array(n);
  }

  push(item: number, key: number): void {
    if (this.size === this.items.length) this.grow();
    const items = this.items;
    const keys = this.keys;
    let pos = this.size++;
    while (pos > 0) {
      const up = (pos - 1) >> 1;
      if (keys[up]! <= key) break;
      items[pos] = items[up]!;
      keys[pos] = keys[up]!;
      pos = up;
    }
    items[pos] = item;
    keys[pos] = key;
  }

  /** Key of the smallest pair (undefined behaviour when empty: check `size`). */
  topKey(): number {
    return this.keys[0]!;
  }

  /** Removes the smallest pair and returns its item (check `size` first). */
  pop(): number {
    const items = this.items;
    const keys = this.keys;
    const top = items[0]!;
    const last = --this.size;
    if (last > 0) {
      const lastItem = items[last]!;
      const lastKey = keys[last]!;
      let pos = 0;
      for (;;) {
        let c = 2 * pos + 1;
        if (c >= last) break;
        if (c + 1 < last && keys[c + 1]! < keys[c]!) c++;
        if (keys[c]! >= lastKey) break;
        items[pos] = items[c]!;
        keys[pos] = keys[c]!;
        pos = c;
      }
      items[pos] = lastItem;
      keys[pos] = lastKey;
    }
    return top;
  }

  /** Empties the heap, keeping its storage for the next search. */
  clear(): void {
    this.size = 0;
  }

  private grow(): void {
    const items = new Int32Array(this.items.length * 2);
    const keys = new Float64Array(this.items.length * 2);
    items.set(this.items);
    keys.set(this.keys);
    this.items = items;
    this.keys = keys;
  }
}
