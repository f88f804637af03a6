import { describe, expect, it } from 'vitest';
import { Rng } from '../../../src/core/rng.js';
import { GridSlam, type GridSlamInfo } from '../../../src/slam/grid/index.js';
import { box, castScan, clutteredRoom } from './synthetic.js';

describe('GridSlam when the map stops making sense', () => {
  it('rejects, gets lost, then starts a new map segment; every scan still gets one pose', () => {
    const rng = new Rng(8);
    const slam = new GridSlam();
    const room = clutteredRoom();
    // Somewhere else entirely: a small bare room whose walls fall in the first room's free space.
    const other = box(-0.6, -0.5, 1.2, 0.7);
    const infos: GridSlamInfo[] = [];
    const pose = (k: number) => ({ x: 0.3 + 0.01 * k, y: 0, theta: 0.02 * k });
    for (let k = 0; k < 40; k++) {
      const walls = k < 20 ? room : other;
      const u = slam.update(castScan(walls, pose(k), { sigma: 0.005, rng, stamp: k * 0.2 }), { stamp: k * 0.2, pose: pose(k) });
      infos.push(u.info as GridSlamInfo);
    }
    const firstReject = infos.findIndex((i) => !i.corrected);
    expect(firstReject).toBe(20);
    expect(infos[20]!.note).toMatch(/scan not inserted/);
    const lost = infos.findIndex((i) => /lost: 3 scan/.test(i.warning ?? ''));
    expect(lost).toBe(22);
    const split = infos.findIndex((i) => /started map segment 1/.test(i.warning ?? ''));
    expect(split).toBe(25);
    expect(infos[26]!.note).toMatch(/first scan of map segment 1/);
    expect(infos[26]!.nodeAdded).toBe(true);
    expect(infos[39]!.segment).toBe(1);
    expect(infos[39]!.corrected).toBe(true); // tracking again, in the new segment
    expect(slam.trajectory().length).toBe(40);
  });
});
