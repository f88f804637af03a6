import { describe, expect, it } from 'vitest';
import { between, compose, type Pose2 } from '../../src/core/pose.js';
import { Rng } from '../../src/core/rng.js';
import {
  combineProfiles,
  FAULT_PROFILE_NAMES,
  OdometryFaultInjector,
  validateFaults,
  NO_FAULTS,
  type FaultedSample,
  type OdometryFaultParams,
} from '../../src/sim/odometry-faults.js';

/** A robot driving a gentle curve at 5 Hz: 4 cm and 1° per scan; ranges tag the scan index. */
function drive(n: number): { stamp: number; odom: Pose2; ranges: Float32Array }[] {
  const out = [];
  let p: Pose2 = { x: 0, y: 0, theta: 0 };
  for (let k = 0; k < n; k++) {
    if (k > 0) p = compose(p, { x: 0.04, y: 0, theta: Math.PI / 180 });
    out.push({ stamp: k * 0.2, odom: p, ranges: new Float32Array([k, k + 0.5]) });
  }
  return out;
}

function runFaults(params: Partial<OdometryFaultParams>, seed: number, n = 2000): { input: ReturnType<typeof drive>; out: (FaultedSample | null)[]; inj: OdometryFaultInjector } {
  const input = drive(n);
  const inj = new OdometryFaultInjector(params, new Rng(seed));
  return { input, out: input.map((s) => inj.next(s)), inj };
}

const near = (a: Pose2, b: Pose2, tol = 1e-9): boolean => Math.hypot(a.x - b.x, a.y - b.y) < tol && Math.abs(a.theta - b.theta) < tol;

describe('odometry faults', () => {
  it('with no faults passes every sample through untouched', () => {
    const { input, out } = runFaults({}, 1, 200);
    out.forEach((o, k) => {
      expect(o).not.toBeNull();
      expect(near(o!.odom, input[k]!.odom)).toBe(true);
      expect(o!.stamp).toBe(input[k]!.stamp);
      expect(o!.ranges).toBe(input[k]!.ranges);
      expect(o!.events).toEqual([]);
    });
  });

  it('stall: the report freezes for 1–6 scans while the robot moves, then catches up with the whole motion in one step', () => {
    const { input, out, inj } = runFaults({ stallRate: 0.03 }, 7);
    expect(inj.counts.stall).toBeGreaterThan(20);
    let run = 0;
    const runs: number[] = [];
    for (let k = 1; k < out.length; k++) {
      const o = out[k]!;
      const frozen = near(o.odom, out[k - 1]!.odom);
      if (frozen) {
        expect(o.events).toContain('stall');
        run++;
      } else {
        if (run > 0) {
          runs.push(run);
          // The catch-up reports exactly where the odometry is: no motion lost, all of it at once.
          expect(o.events).toContain('catch-up');
          const jump = between(out[k - 1]!.odom, o.odom);
          expect(Math.hypot(jump.x, jump.y)).toBeGreaterThan(0.04 * run);
        }
        run = 0;
        expect(near(o.odom, input[k]!.odom, 1e-9)).toBe(true);
      }
    }
    expect(Math.min(...runs)).toBe(1);
    expect(Math.max(...runs)).toBe(6);
  });

  it('slip bursts: the report gains phantom travel or loses a push, and the error stays after the burst', () => {
    const { input, out, inj } = runFaults({ slipRate: 0.02, slipDistance: 0.1 }, 3);
    expect(inj.counts['slip-spin']).toBeGreaterThan(5);
    expect(inj.counts['slip-push']).toBeGreaterThan(5);
    for (let k = 1; k < out.length; k++) {
      const rep = between(out[k - 1]!.odom, out[k]!.odom);
      const tru = between(input[k - 1]!.odom, input[k]!.odom);
      const err = Math.hypot(rep.x - tru.x, rep.y - tru.y);
      if (out[k]!.events.length === 0) expect(err).toBeLessThan(1e-9);
      else {
        // A burst's error per scan is 0.25–1 × slipDistance (half of it for a spinning wheel's travel).
        expect(err).toBeGreaterThan(0.01);
        expect(err).toBeLessThan(0.1 + 1e-9);
      }
    }
    const last = out[out.length - 1]!.odom;
    expect(Math.hypot(last.x - input[input.length - 1]!.odom.x, last.y - input[input.length - 1]!.odom.y)).toBeGreaterThan(0.05);
  });

  it('stream: scans are dropped or repeat the last ranges at about their rates; stamps jitter and sometimes go backwards', () => {
    const { input, out, inj } = runFaults({ dropRate: 0.05, repeatRate: 0.05, stampJitter: 0.002, stampBackRate: 0.02 }, 11, 4000);
    const dropped = out.filter((o) => o === null).length;
    expect(dropped / 4000).toBeGreaterThan(0.03);
    expect(dropped / 4000).toBeLessThan(0.07);
    expect(inj.counts.drop).toBe(dropped);
    let prev: FaultedSample | null = null;
    let backs = 0;
    for (let k = 0; k < out.length; k++) {
      const o = out[k];
      if (!o) continue;
      // Odometry is never touched by stream faults.
      expect(near(o.odom, input[k]!.odom, 1e-9)).toBe(true);
      if (o.events.includes('repeat')) expect(Array.from(o.ranges)).toEqual(Array.from(prev!.ranges));
      else expect(o.ranges[0]).toBe(k);
      if (o.events.includes('stamp-back')) {
        backs++;
        expect(o.stamp).toBeLessThan(prev!.stamp);
        expect(prev!.stamp - o.stamp).toBeLessThanOrEqual(0.005);
      } else expect(Math.abs(o.stamp - input[k]!.stamp)).toBeLessThan(0.012);
      prev = o;
    }
    expect(backs).toBeGreaterThan(30);
    expect(inj.counts.repeat).toBeGreaterThan(120);
  });

  it('kidnap: the scans while carried never arrive and the odometry misses that motion', () => {
    const { input, out, inj } = runFaults({ kidnapRate: 0.005, kidnapDistance: 0.5 }, 5);
    expect(inj.counts.kidnap).toBeGreaterThan(3);
    expect(inj.counts['put-down']).toBe(inj.counts.kidnap);
    let last = -1;
    for (let k = 0; k < out.length; k++) {
      const o = out[k];
      if (!o) continue;
      if (o.events.includes('put-down')) {
        // Carried ≥ 0.5 m (13 scans of 4 cm): the report did not move at all.
        expect(k - last).toBeGreaterThanOrEqual(13);
        expect(near(o.odom, out[last]!.odom)).toBe(true);
      } else if (last >= 0) {
        expect(near(between(out[last]!.odom, o.odom), between(input[last]!.odom, input[k]!.odom), 1e-9)).toBe(true);
      }
      last = k;
    }
  });

  it('replays exactly for a seed; dropping scans leaves the stall events where they were', () => {
    const a = runFaults(combineProfiles(['real']).faults, 4);
    const b = runFaults(combineProfiles(['real']).faults, 4);
    expect(JSON.stringify(a.out)).toEqual(JSON.stringify(b.out));
    const stallsOnly = runFaults({ stallRate: 0.02 }, 9).out.map((o) => o?.events.includes('stall') ?? null);
    const withDrops = runFaults({ stallRate: 0.02, dropRate: 0.1 }, 9).out.map((o) => o?.events.includes('stall') ?? null);
    for (let k = 0; k < stallsOnly.length; k++) if (withDrops[k] !== null) expect(withDrops[k]).toBe(stallsOnly[k]);
  });

  it('every profile is valid, and bad parameters are refused with the field named', () => {
    for (const n of FAULT_PROFILE_NAMES) expect(validateFaults(combineProfiles([n]).faults)).toBeNull();
    expect(validateFaults({ ...NO_FAULTS, stallRate: 1.5 })).toMatch(/^stallRate:/);
    expect(validateFaults({ ...NO_FAULTS, stallMinScans: 4, stallMaxScans: 2 })).toMatch(/stallMinScans/);
    expect(validateFaults({ ...NO_FAULTS, dropRate: 0.6, kidnapRate: 0.5 })).toMatch(/no scan would ever arrive/);
    expect(() => new OdometryFaultInjector({ slipDistance: NaN }, new Rng(1))).toThrow(/slipDistance/);
  });
});
