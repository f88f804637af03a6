/**
 * The scan-pair alignment behind `rumbo bench reference`: two scans alone say their relative
 * pose, from a start a few degrees and centimetres off, and say nothing when they share no lines.
 */
import { describe, expect, it } from 'vitest';
import { angleDiff } from '../../src/core/angle.js';
import { between, compose } from '../../src/core/pose.js';
import { Rng } from '../../src/core/rng.js';
import { alignPair } from '../../bench/lib/pair-icp.js';
import { castScan, clutteredRoom } from '../slam/grid/synthetic.js';

const room = clutteredRoom();
const rng = new Rng(11);
const p0 = { x: 0.2, y: 0.1, theta: 0.3 };
const p1 = compose(p0, { x: 0.25, y: 0.05, theta: 0.35 });
// A 180° laser like the shared logs' SICK, 1 cm of range noise.
const opts = { beams: 181, fov: Math.PI, rangeMax: 8, sigma: 0.01, rng };
const a = castScan(room, p0, opts);
const b = castScan(room, p1, opts);
const truth = between(p0, p1);

describe('scan-pair alignment (bench reference)', () => {
  it('finds the relative pose from 3° and 5 cm off, and the residual falls to the noise', () => {
    const start = compose(truth, { x: 0.04, y: -0.03, theta: (3 * Math.PI) / 180 });
    const r = alignPair(a, b, start)!;
    expect(r).not.toBeNull();
    expect(Math.abs(angleDiff(r.pose.theta, truth.theta)) * (180 / Math.PI)).toBeLessThan(0.15);
    expect(Math.hypot(r.pose.x - truth.x, r.pose.y - truth.y)).toBeLessThan(0.006);
    expect(r.residualAtStart).toBeGreaterThan(2 * r.residual);
    expect(r.residual).toBeLessThan(0.012);
    // From the truth it stays there.
    const still = alignPair(a, b, truth)!;
    expect(Math.abs(angleDiff(still.pose.theta, truth.theta)) * (180 / Math.PI)).toBeLessThan(0.15);
  });

  it('says nothing when the scans share no lines (one of them saw only open space)', () => {
    const empty = castScan([], p1, opts);
    expect(alignPair(a, empty, truth)).toBeNull();
    expect(alignPair(empty, b, truth)).toBeNull();
  });
});
