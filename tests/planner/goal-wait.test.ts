import { describe, expect, it } from 'vitest';
import type { PlannerInput } from '../../src/core/contracts.js';
import type { Point2 } from '../../src/core/pose.js';
import { GoalWait } from '../../src/planner/goal-wait.js';
import type { TierResult } from '../../src/planner/grid-tiers.js';
import type { CostMap } from '../../src/planner/inflation.js';

const CONFIRM = 8;
const APPROACH = 0.3;
const costMap = { options: { blockedRadius: 0.25 } } as unknown as CostMap;
const goal = { x: 4, y: -2 };
const input = (x: number, y: number, time: number) => ({ pose: { x, y, theta: 0 }, goal, time }) as unknown as PlannerInput;

/** A path found (ending `moved` metres from the goal when the goal's cell is blocked). */
function found(path: Point2[], moved = 0): Extract<TierResult, { ok: true }> {
  return { ok: true, tier: 'comfortable', path, result: { ok: true, path, cells: [], lengthM: 0, expanded: 0, costMap, goalMovedM: moved, towardGoal: false } } as unknown as Extract<TierResult, { ok: true }>;
}
const blocked = { ok: false, result: { ok: false, code: 'goal-blocked', reason: 'the goal is on an obstacle', expanded: 0, costMap }, tight: null } as unknown as TierResult;
const noPath = { ok: false, result: { ok: false, code: 'no-path', reason: 'walled off', expanded: 0, costMap }, tight: null } as unknown as TierResult;
const nearPath = found([{ x: 0, y: 0.5 }, { x: 3, y: 0.5 }, { x: 3, y: -1.7 }]);
const unreachable = () => noPath;

describe('GoalWait', () => {
  it('at a blocked goal follows the path to its neighbourhood, with its length', () => {
    const w = new GoalWait(CONFIRM, APPROACH);
    expect([w.approaching, w.reason, w.since]).toEqual([false, '', null]);
    const j = w.judge(blocked, input(0, 0, 0), () => nearPath);
    expect(j.ok).toBe(true);
    expect(j.ok && j.lengthM).toBeCloseTo(3 + 2.2, 12);
    expect(w.approaching).toBe(true);
    expect(w.reason).toBe('the goal is on an obstacle');
    // Far from the goal the wait has not started.
    expect(w.since).toBeNull();
  });

  it('starts the wait only next to the goal (approach radius + 0.2 m), and reports unreachable after exactly `confirm` seconds', () => {
    const w = new GoalWait(CONFIRM, APPROACH);
    // 0.51 m away: not next to it.
    expect(w.judge(blocked, input(4, -2.51, 10), () => nearPath).ok).toBe(true);
    expect(w.since).toBeNull();
    // 0.5 m away (0.3 + 0.2): next to it.
    expect(w.judge(blocked, input(4, -2.5, 11), () => nearPath).ok).toBe(true);
    expect(w.since).toBe(11);
    expect(w.judge(blocked, input(4, -2.5, 18.9), () => nearPath).ok).toBe(true);
    const end = w.judge(blocked, input(4, -2.5, 19), () => nearPath);
    expect(end).toEqual({ ok: false, reason: 'the goal is on an obstacle', goalBlocked: true, confirm: 0 });
    // Moving away resets the wait.
    expect(w.judge(blocked, input(2, -2, 20), () => nearPath).ok).toBe(true);
    expect(w.since).toBeNull();
  });

  it('with no way even near the goal says how long the wait still has to run', () => {
    const w = new GoalWait(CONFIRM, APPROACH);
    const first = w.judge(blocked, input(1, 1, 3), unreachable);
    expect(first).toEqual({ ok: false, reason: 'the goal is on an obstacle', goalBlocked: true, confirm: CONFIRM });
    expect(w.approaching).toBe(false);
    const later = w.judge(blocked, input(1, 1, 5.5), unreachable);
    expect(later).toMatchObject({ ok: false, goalBlocked: true, confirm: CONFIRM - 2.5 });
    expect(w.judge(blocked, input(1, 1, 30), unreachable)).toMatchObject({ confirm: 0 });
  });

  it('a goal moved off its blocked cell: goes there, and at the goal waits the same `confirm` before giving up', () => {
    const w = new GoalWait(CONFIRM, APPROACH);
    const moved = found([{ x: 0, y: 0 }, { x: 4, y: -1.8 }], 0.2);
    const far = w.judge(moved, input(0, 0, 0), unreachable);
    expect(far.ok).toBe(true);
    expect(w.approaching).toBe(true);
    expect(w.reason).toBe('the goal (4.00, -2.00) is closer than 0.25 m to an obstacle on the map');
    expect(w.judge(moved, input(4, -1.7, 2), unreachable).ok).toBe(true);
    expect(w.since).toBe(2);
    expect(w.judge(moved, input(4, -1.7, 9.99), unreachable).ok).toBe(true);
    expect(w.judge(moved, input(4, -1.7, 10), unreachable)).toEqual({ ok: false, reason: w.reason, goalBlocked: true, confirm: 0 });
  });

  it('an open goal clears the wait; no path at all is not a blocked goal; reset forgets both', () => {
    const w = new GoalWait(CONFIRM, APPROACH);
    w.judge(blocked, input(4, -2.4, 1), () => nearPath);
    expect(w.since).toBe(1);
    const open = w.judge(found([{ x: 4, y: -2.4 }, goal]), input(4, -2.4, 2), unreachable);
    expect(open.ok).toBe(true);
    expect(w.since).toBeNull();
    expect(w.approaching).toBe(false);
    expect(w.judge(noPath, input(0, 0, 3), unreachable)).toEqual({ ok: false, reason: 'walled off', goalBlocked: false, confirm: null });
    w.judge(blocked, input(4, -2.4, 4), () => nearPath);
    expect(w.approaching).toBe(true);
    w.reset();
    expect(w.approaching).toBe(false);
    expect(w.since).toBeNull();
  });
});
