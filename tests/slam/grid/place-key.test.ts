// Place keys choose which far submap a global loop-closure search looks in: scans taken at one
// place must have close keys however the robot was turned, and other places keys farther off.
import { describe, expect, it } from 'vitest';
import { keyDistance, mostAlike, ringKey } from '../../../src/slam/grid/place-key.js';
import { Submap } from '../../../src/slam/grid/submap.js';
import { box, castScan, clutteredRoom, type Wall } from './synthetic.js';
import type { Pose2 } from '../../../src/core/pose.js';

/** A scan's returns in the robot frame, packed x, y (as GridSlam's nodes keep them). */
function points(walls: Wall[], pose: Pose2, rangeMax = 8): Float64Array {
  const scan = castScan(walls, pose, { rangeMax });
  const out: number[] = [];
  scan.ranges.forEach((r, i) => {
    if (!Number.isFinite(r)) return;
    const a = scan.angleMin + i * scan.angleIncrement;
    out.push(r * Math.cos(a), r * Math.sin(a));
  });
  return new Float64Array(out);
}

describe('GridSlam place keys', () => {
  it('at one place every heading gives a close key; another place of the room, or another room, a farther one', () => {
    const room = clutteredRoom();
    const here = ringKey(points(room, { x: 0, y: 0, theta: 0 }));
    let worstTurned = 0;
    for (let k = 1; k < 8; k++) worstTurned = Math.max(worstTurned, keyDistance(here, ringKey(points(room, { x: 0, y: 0, theta: (k * Math.PI) / 4 + 0.1 }))));
    const elsewhere = keyDistance(here, ringKey(points(room, { x: 2.6, y: 2.2, theta: 0 })));
    const otherRoom = keyDistance(here, ringKey(points(box(0, 0, 10, 1.5), { x: 5, y: 0.75, theta: 0 })));
    expect(worstTurned).toBeLessThan(0.5 * elsewhere);
    expect(worstTurned).toBeLessThan(0.5 * otherRoom);
  });

  it('shares of occupied sectors per ring: a wall all round at 1.2 m fills one ring, far returns do not count', () => {
    const ring: number[] = [];
    for (let i = 0; i < 360; i++) ring.push(1.2 * Math.cos((i * Math.PI) / 180), 1.2 * Math.sin((i * Math.PI) / 180));
    ring.push(30, 0); // beyond the last ring
    const key = ringKey(new Float64Array(ring));
    expect(key[2]).toBe(1); // 1.0–1.5 m
    expect([...key].reduce((s, v) => s + v, 0)).toBe(1);
    // Half a circle fills half the sectors.
    const half = ringKey(new Float64Array(ring.slice(0, 360)));
    expect(half[2]).toBeCloseTo(0.5, 1);
    expect(keyDistance(key, key)).toBe(0);
    expect(ringKey(new Float64Array(0)).every((v) => v === 0)).toBe(true);
  });

  it('of many submaps, the one holding the node taken where the robot is now, turned round', () => {
    const room = clutteredRoom();
    const long = box(0, 0, 10, 1.5);
    // Nodes 0–29 along the long room, 30–39 at places in the cluttered one.
    const keys: Float32Array[] = [];
    for (let n = 0; n < 30; n++) keys.push(ringKey(points(long, { x: 0.5 + 0.3 * n, y: 0.75, theta: 0 })));
    for (let n = 0; n < 10; n++) keys.push(ringKey(points(room, { x: -1.5 + 0.5 * n, y: -1.5 + 0.4 * n, theta: n })));
    const submaps = [0, 1, 2, 3, 4, 5, 6, 7].map((i) => new Submap(i, 0.05, 0));
    keys.forEach((_, n) => submaps[Math.floor(n / 5)]!.nodes.push(n));
    const here = ringKey(points(room, { x: 1.0, y: 0.5, theta: 2.5 })); // node 35's place, turned
    const found = mostAlike(here, submaps, (n) => keys[n]!);
    expect(found?.node).toBe(35);
    expect(found?.submap.index).toBe(7);
    expect(mostAlike(here, [], (n) => keys[n]!)).toBeNull();
  });
});
