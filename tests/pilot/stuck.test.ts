import { describe, expect, it } from 'vitest';
import type { Planner, PlannerInput, PlannerOutput } from '../../src/core/contracts.js';
import { Pilot } from '../../src/pilot/pilot.js';
import { StuckDetector } from '../../src/pilot/stuck.js';
import { FakeRobot, OdometryMapper, rect, type Wall } from './doubles.js';

/**
 * Until it has been reset `recoverAfter` times it steers for a point behind the wall at
 * x = 2 (the safety layer stops it and turns it away, and it turns straight back); after
 * that it steers for the real goal. Counts its resets.
 */
class Fixated implements Planner {
  readonly name = 'fixated';
  resets = 0;
  constructor(private readonly recoverAfter: number) {}
  step(i: PlannerInput): PlannerOutput {
    const d = Math.hypot(i.goal.x - i.pose.x, i.goal.y - i.pose.y);
    if (d < 0.15) return { kind: 'done' };
    const target = this.resets < this.recoverAfter ? { x: 5, y: 0 } : i.goal;
    const err = Math.atan2(target.y - i.pose.y, target.x - i.pose.x) - i.pose.theta;
    const e = Math.atan2(Math.sin(err), Math.cos(err));
    if (Math.abs(e) > 0.2) return { kind: 'drive', cmd: { left: -0.1 * Math.sign(e), right: 0.1 * Math.sign(e) } };
    return { kind: 'drive', cmd: { left: 0.2 - e * 0.1, right: 0.2 + e * 0.1 } };
  }
  reset(): void {
    this.resets++;
  }
}

describe('StuckDetector', () => {
  it('asks for replans after a window with no progress, then gives up with a reason', () => {
    const s = new StuckDetector({ window: 5, minProgress: 0.1, maxRecoveries: 2 });
    const verdicts = [];
    for (let t = 0; t <= 16; t += 0.5) verdicts.push(s.update(t, { x: 1, y: 1 }, 3));
    const kinds = verdicts.map((v) => v.kind);
    expect(kinds.filter((k) => k === 'replan')).toHaveLength(2);
    const last = verdicts.find((v) => v.kind === 'give-up');
    expect(last && last.kind === 'give-up' && last.why).toMatch(/stuck: no progress at \(1\.00, 1\.00\)/);
  });
  it('moving resets it', () => {
    const s = new StuckDetector({ window: 5, minProgress: 0.1, maxRecoveries: 0 });
    for (let t = 0; t <= 30; t += 0.5) expect(s.update(t, { x: t * 0.05, y: 0 }, 10).kind).toBe('ok');
  });
});

describe('Pilot stuck recovery', () => {
  const walls: Wall[] = [...rect(-1, -1, 2, 3)];
  it('a planner pushing into a wall is made to replan, and recovers when the replan helps', async () => {
    const robot = new FakeRobot(walls, { x: 0, y: 0, theta: 0 });
    const planner = new Fixated(1);
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), planner, goal: { x: 0, y: 2 }, stuck: { window: 6 } });
    const f = await pilot.run(undefined, { maxSeconds: 120 });
    expect(f.outcome?.kind).toBe('reached');
    expect(f.metrics.stuckReplans).toBe(1);
    expect(planner.resets).toBe(1);
    expect(robot.collisions).toBe(0);
  });
  it('gives up with a reason when replanning does not help (never an endless loop)', async () => {
    const robot = new FakeRobot(walls, { x: 0, y: 0, theta: 0 });
    const planner = new Fixated(99);
    const pilot = new Pilot({ robot, slam: new OdometryMapper(), planner, goal: { x: 0, y: 2 }, stuck: { window: 4, maxRecoveries: 2 } });
    const f = await pilot.run(undefined, { maxSeconds: 120 });
    expect(f.outcome?.kind).toBe('unreachable');
    expect(f.outcome?.reason).toMatch(/stuck: no progress .* after 2 replans/);
    expect(f.time).toBeLessThan(40);
    expect(planner.resets).toBe(2);
  });
});

describe('StuckDetector at its bounds', () => {
  // Powers of two, so that "exactly minProgress" is exact.
  const o = { window: 10, minProgress: 0.25, maxRecoveries: 2 };

  it('a move of exactly minProgress is progress, a hair less is not', () => {
    const d = new StuckDetector(o);
    d.update(0, { x: 0, y: 0 }, 4);
    expect(d.update(5, { x: 0.25, y: 0 }, 4)).toEqual({ kind: 'ok' }); // progress: the window restarts at t = 5
    expect(d.update(14, { x: 0.25, y: 0 }, 4)).toEqual({ kind: 'ok' }); // 9 s since
    expect(d.update(15, { x: 0.25, y: 0 }, 4)).toEqual({ kind: 'replan', count: 1 });
    const e = new StuckDetector(o);
    e.update(0, { x: 0, y: 0 }, 4);
    e.update(5, { x: 0.2499, y: 0 }, 4);
    expect(e.update(10, { x: 0.2499, y: 0 }, 4)).toEqual({ kind: 'replan', count: 1 });
  });

  it('getting minProgress closer to the goal is progress too, without moving that far', () => {
    // The goal distance is the planner's, along the way: it can shrink more than the robot moved.
    const d = new StuckDetector(o);
    d.update(0, { x: 0, y: 0 }, 4);
    // At the end of the window, exactly minProgress closer: progress, the window restarts.
    expect(d.update(10, { x: 0.01, y: 0 }, 3.75)).toEqual({ kind: 'ok' });
    expect(d.update(19, { x: 0.02, y: 0 }, 3.5000001)).toEqual({ kind: 'ok' });
    expect(d.update(20, { x: 0.02, y: 0 }, 3.5000001)).toEqual({ kind: 'replan', count: 1 });
  });

  it('reset forgets both the place and the replans counted', () => {
    const d = new StuckDetector(o);
    d.update(0, { x: 0, y: 0 }, 4);
    expect(d.update(10, { x: 0, y: 0 }, 4)).toEqual({ kind: 'replan', count: 1 });
    expect(d.update(20, { x: 0, y: 0 }, 4)).toEqual({ kind: 'replan', count: 2 });
    d.reset();
    // Still in the same place: a new anchor from now, and the count starts again (without the
    // reset this would be the third stuck window in a row: give up).
    expect(d.update(21, { x: 0, y: 0 }, 4)).toEqual({ kind: 'ok' });
    expect(d.update(30, { x: 0, y: 0 }, 4)).toEqual({ kind: 'ok' });
    expect(d.update(31, { x: 0, y: 0 }, 4)).toEqual({ kind: 'replan', count: 1 });
  });
});
