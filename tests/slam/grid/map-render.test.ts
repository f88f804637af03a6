import { describe, expect, it } from 'vitest';
import { MapRenderer, renderSubmaps, type PlacedSubmap } from '../../../src/slam/grid/map-render.js';
import type { FrozenGrid } from '../../../src/slam/grid/frozen-grid.js';
import { Rng } from '../../../src/core/rng.js';

/** A random frozen submap: a few metres of cells, some unknown (0), some probabilities. */
function randomSubmap(rng: Rng): FrozenGrid {
  const width = rng.int(20, 60);
  const height = rng.int(20, 60);
  const data = new Uint8Array(width * height);
  for (let k = 0; k < data.length; k++) data[k] = rng.chance(0.3) ? 0 : rng.int(1, 255);
  return { resolution: 0.05, originX: rng.uniform(-1, 0), originY: rng.uniform(-1, 0), width, height, data };
}

function place(rng: Rng, g: FrozenGrid, spread: number): PlacedSubmap {
  return { grid: g, toMap: { x: rng.uniform(-spread, spread), y: rng.uniform(-spread, spread), theta: rng.uniform(-Math.PI, Math.PI) } };
}

describe('MapRenderer (incremental global grid)', () => {
  it('gives exactly the full render while submaps finish, move and the map grows', () => {
    const rng = new Rng(11);
    const renderer = new MapRenderer(0.05, 40, 0);
    const finished: PlacedSubmap[] = [];
    let spread = 1;
    for (let step = 0; step < 40; step++) {
      // Two live submaps that change every call, like the active submaps of GridSlam.
      const live = [place(rng, randomSubmap(rng), spread), place(rng, randomSubmap(rng), spread)];
      if (step % 3 === 0) finished.push(place(rng, randomSubmap(rng), spread));
      if (step % 11 === 10) {
        // A loop closure: every finished submap moves a little.
        for (const f of finished) f.toMap = { ...f.toMap, x: f.toMap.x + 0.01, theta: f.toMap.theta + 0.001 };
      }
      spread += 0.1; // the map grows past the padding now and then
      const got = renderer.render(finished, live);
      const want = renderSubmaps([...finished, ...live], 0.05);
      expect([got.originX, got.originY, got.width, got.height]).toEqual([want.originX, want.originY, want.width, want.height]);
      expect(Buffer.from(got.data.buffer).equals(Buffer.from(want.data.buffer))).toBe(true);
    }
    expect(renderer.stats.incremental).toBeGreaterThan(renderer.stats.rebuilds);
    expect(renderer.stats.rebuilds).toBeGreaterThan(1);
  });

  it('redraws a finished submap only when it moved by more than the tolerance', () => {
    const rng = new Rng(5);
    const renderer = new MapRenderer(0.05, 40, 0.25);
    const sub = place(rng, randomSubmap(rng), 1);
    const drawnAt = { ...sub.toMap };
    renderer.render([sub], []);
    sub.toMap = { ...drawnAt, x: drawnAt.x + 0.005 }; // 0.1 cell: keep the drawn placement
    const nudged = renderer.render([sub], []);
    const atDrawn = renderSubmaps([{ grid: sub.grid, toMap: drawnAt }], 0.05);
    expect(Buffer.from(nudged.data.buffer).equals(Buffer.from(atDrawn.data.buffer))).toBe(true);
    expect(renderer.stats.rebuilds).toBe(1);
    sub.toMap = { ...drawnAt, x: drawnAt.x + 0.05 }; // a whole cell: redraw where it is now
    const moved = renderer.render([sub], []);
    const atNew = renderSubmaps([sub], 0.05);
    expect(renderer.stats.rebuilds).toBe(2);
    expect(Buffer.from(moved.data.buffer).equals(Buffer.from(atNew.data.buffer))).toBe(true);
  });

  it('gives the same grid whatever grids were asked for before, when commits follow the updates', () => {
    // Two renderers see the same updates (commit after each); one is asked for a grid after
    // every update, the other only at the end (a view that looks often, and one that never does).
    const rng = new Rng(23);
    const often = new MapRenderer(0.05);
    const once = new MapRenderer(0.05);
    const finished: PlacedSubmap[] = [];
    for (let step = 0; step < 30; step++) {
      if (step % 4 === 0) finished.push(place(rng, randomSubmap(rng), 2));
      // Pose graph optimisation nudging every finished submap by a tenth of a cell.
      if (step % 5 === 4) for (const f of finished) f.toMap = { ...f.toMap, x: f.toMap.x + 0.005 };
      often.commit(finished);
      once.commit(finished);
      often.render(finished, []);
    }
    const a = once.render(finished, []);
    const b = often.render(finished, []);
    expect([b.originX, b.originY, b.width, b.height]).toEqual([a.originX, a.originY, a.width, a.height]);
    expect(Buffer.from(b.data.buffer).equals(Buffer.from(a.data.buffer))).toBe(true);
  });

  it('draws log-odds as ROS occupancy: unknown −1, walls high, free low', () => {
    const data = new Uint8Array([0, 255, 1, 128]);
    const g: FrozenGrid = { resolution: 0.05, originX: 0, originY: 0, width: 4, height: 1, data };
    const out = new MapRenderer(0.05).render([{ grid: g, toMap: { x: 0, y: 0, theta: 0 } }], []);
    const row = Array.from(out.data.subarray(0, out.width));
    expect(row.slice(0, 4)).toEqual([-1, 100, 0, 50]);
  });
});
