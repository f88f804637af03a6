import { describe, expect, it } from 'vitest';
import { Lds, applyLidarNoise } from '../../src/sim/lidar.js';
import { World } from '../../src/sim/world.js';
import { Simulator } from '../../src/sim/simulator.js';
import { Rng } from '../../src/core/rng.js';
import { DEFAULT_LIDAR, DEFAULT_LIDAR_NOISE, type LidarNoise } from '../../src/core/params.js';
import { squareRoom, testScene } from './helpers.js';

const NONE: LidarNoise = { ...DEFAULT_LIDAR_NOISE, model: 'none' };

function stats(xs: number[]): { mean: number; sd: number } {
  const mean = xs.reduce((a, b) => a + b, 0) / xs.length;
  const v = xs.reduce((a, b) => a + (b - mean) ** 2, 0) / (xs.length - 1);
  return { mean, sd: Math.sqrt(v) };
}

describe('LDS model', () => {
  it('returns the first wall per 1° beam, beam 0 forward, counter-clockwise', () => {
    const world = new World([...squareRoom(2), [1, -0.5, 1, 0.5]]); // a board 1 m ahead
    const lds = new Lds(world, DEFAULT_LIDAR, NONE, new Rng(1));
    const scan = lds.measure({ x: 0, y: 0, theta: Math.PI / 2 }, 3.2);
    expect(scan.stamp).toBe(3.2);
    expect(scan.ranges.length).toBe(360);
    expect(scan.angleIncrement).toBeCloseTo(Math.PI / 180, 15);
    expect(scan.angleMin).toBe(0);
    expect(scan.ranges[0]).toBeCloseTo(2, 5); // facing +y: the wall at y = 2
    expect(scan.ranges[270]).toBeCloseTo(1, 5); // robot's right = world +x: the board
    expect(scan.ranges[90]).toBeCloseTo(2, 5); // robot's left = world −x
  });

  it('reports returns outside [rangeMin, rangeMax] as NaN', () => {
    const world = new World([
      [0.1, -1, 0.1, 1], // 0.1 m ahead: below rangeMin 0.15
      [-8, -1, -8, 1], // 8 m behind: beyond rangeMax 6
    ]);
    const lds = new Lds(world, DEFAULT_LIDAR, NONE, new Rng(1));
    const scan = lds.measure({ x: 0, y: 0, theta: 0 }, 0);
    expect(scan.ranges[0]).toBeNaN();
    expect(scan.ranges[180]).toBeNaN();
    expect(scan.ranges[90]).toBeNaN(); // nothing at all
    expect(scan.rangeMin).toBe(0.15);
    expect(scan.rangeMax).toBe(6);
  });

  it('applies the mount yaw to beam 0 and reports it as angleMin', () => {
    const world = new World([[1, -5, 1, 5]]);
    const lds = new Lds(world, { ...DEFAULT_LIDAR, mountYaw: Math.PI / 3 }, NONE, new Rng(1));
    const scan = lds.measure({ x: 0, y: 0, theta: 0 }, 0);
    expect(scan.angleMin).toBeCloseTo(Math.PI / 3, 15);
    expect(scan.ranges[0]).toBeCloseTo(1 / Math.cos(Math.PI / 3), 5);
    expect(scan.ranges[300]).toBeCloseTo(1, 5); // 60° + 300° = 360°: straight ahead
  });

  it('seed noise (thesis 5.1) is multiplicative and uniform within ±f', () => {
    const f = 0.05;
    const ideal = new Float32Array(20000).fill(3);
    const out = new Float32Array(ideal.length);
    applyLidarNoise(ideal, DEFAULT_LIDAR, { ...DEFAULT_LIDAR_NOISE, model: 'seed', f }, new Rng(7), out);
    const rel = Array.from(out, (r) => r / 3 - 1);
    expect(Math.max(...rel)).toBeLessThanOrEqual(f + 1e-6);
    expect(Math.min(...rel)).toBeGreaterThanOrEqual(-f - 1e-6);
    const { mean, sd } = stats(rel);
    expect(Math.abs(mean)).toBeLessThan(0.002);
    expect(sd).toBeCloseTo(f / Math.sqrt(3), 3); // uniform on [−f, f]
  });

  it('realistic noise: σ = sigmaRel·ρ + sigmaMin, dropouts and max-range returns become NaN', () => {
    const noise: LidarNoise = { ...DEFAULT_LIDAR_NOISE, model: 'realistic', sigmaRel: 0.01, sigmaMin: 0.002, dropout: 0.03, maxRangeProb: 0.01 };
    for (const rho of [1, 4]) {
      const ideal = new Float32Array(40000).fill(rho);
      const out = new Float32Array(ideal.length);
      applyLidarNoise(ideal, DEFAULT_LIDAR, noise, new Rng(11), out);
      const valid = Array.from(out).filter((r) => !Number.isNaN(r));
      const lost = 1 - valid.length / out.length;
      expect(lost).toBeGreaterThan(0.04 - 0.006);
      expect(lost).toBeLessThan(0.04 + 0.006);
      // Whole millimetres, like the real LDS.
      expect(valid.every((r) => Math.abs(r * 1000 - Math.round(r * 1000)) < 1e-3)).toBe(true);
      const { mean, sd } = stats(valid.map((r) => r - rho));
      const sigma = 0.01 * rho + 0.002;
      expect(Math.abs(mean)).toBeLessThan(sigma / 20);
      expect(sd / sigma).toBeGreaterThan(0.97);
      expect(sd / sigma).toBeLessThan(1.03);
    }
  });

  it('casts each beam from its own time with motion distortion, and only then', () => {
    const scene = testScene(squareRoom(3));
    const still = new Simulator(scene, { motionDistortion: true });
    const ref = new Simulator(scene);
    still.advanceTo(1);
    ref.advanceTo(1);
    expect(Array.from(still.scan().ranges)).toEqual(Array.from(ref.scan().ranges)); // standing still: same

    const a = new Simulator(scene, { motionDistortion: true });
    const b = new Simulator(scene);
    for (const s of [a, b]) {
      s.setWheels({ left: -0.3, right: 0.3 }); // spin at 3 rad/s
      s.advanceTo(2);
    }
    const ra = a.scan().ranges;
    const rb = b.scan().ranges;
    // Spinning CCW: beam i was fired when the robot pointed (n−1−i)/n·0.2 s·3 rad/s less far round.
    let maxDiff = 0;
    for (let i = 0; i < 360; i++) maxDiff = Math.max(maxDiff, Math.abs(ra[i]! - rb[i]!));
    expect(maxDiff).toBeGreaterThan(0.3);
    // The oldest beam (i = 0) saw the world from ~0.6 rad earlier: it equals an undistorted
    // beam that many degrees further round.
    const shift = Math.round(((359 / 360) * 0.2 * 3 * 180) / Math.PI);
    expect(ra[0]!).toBeCloseTo(rb[(360 - shift) % 360]!, 1);
  });

  it('realistic noise means swept scans (what the real LDS does); the thesis model and none stay instantaneous', () => {
    const base = testScene(squareRoom(3));
    const swept = { timeIncrement: 0.2 / 360, scanTime: 0.2 };
    const instant = { timeIncrement: 0, scanTime: 0.2 };
    for (const [model, want] of [['realistic', swept], ['seed', instant], ['none', instant]] as const) {
      const sim = new Simulator({ ...base, noise: { ...base.noise, lidar: { ...base.noise.lidar, model } } });
      expect(sim.motionDistortion).toBe(model === 'realistic');
      sim.advanceTo(1);
      const s = sim.scan();
      expect({ timeIncrement: s.timeIncrement, scanTime: s.scanTime }).toEqual(want);
      // Stamped at the last beam's time: now.
      expect(s.stamp).toBe(sim.time);
    }
    // Either way on request.
    expect(new Simulator(base, { motionDistortion: true }).scan().timeIncrement).toBeCloseTo(0.2 / 360, 15);
  });
});
