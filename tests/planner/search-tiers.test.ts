// searchTiers's choice between its searches, with the searches replaced by stubs that return
// paths of given lengths: the rule's bounds are exact numbers no map would hit.
import { beforeEach, describe, expect, it, vi } from 'vitest';
import type { PlanQuery, PlanResult, PreparedGrid } from '../../src/planner/plan-path.js';

const calls: string[] = [];
const answers: Record<string, PlanResult> = {};
vi.mock('../../src/planner/plan-path.js', async (importOriginal) => ({
  ...(await importOriginal<typeof import('../../src/planner/plan-path.js')>()),
  searchPath: (_prep: unknown, _s: unknown, _g: unknown, q: PlanQuery & { name?: string }) => {
    const name = q.inflation.relaxed ? 'look' : q.name!;
    calls.push(name);
    return answers[name]!;
  },
}));
vi.mock('../../src/planner/passages.js', async (importOriginal) => ({
  ...(await importOriginal<typeof import('../../src/planner/passages.js')>()),
  firstPinch: () => null,
}));
const { searchTiers } = await import('../../src/planner/grid-tiers.js');

const query = (name: string) => ({ name, inflation: {}, grid: {}, preferredClearance: 0.1 }) as unknown as PlanQuery;
const Q = { comfortable: query('comfortable'), tight: query('tight'), look: { radius: 0.2, penalty: 5 } };
const settled = { predicate: () => () => false } as never;
const prep = {} as PreparedGrid;
const path = (lengthM: number): PlanResult => ({ ok: true, path: [{ x: 0, y: 0 }], cells: [], lengthM, expanded: 0, costMap: {} as never, goalMovedM: 0, towardGoal: false });
const fail = (code: 'start-blocked' | 'goal-blocked' | 'no-path'): PlanResult => ({ ok: false, code, reason: code, expanded: 0, costMap: {} as never });
// 5 m apart in both x and y: 1.5 × 5 + 1 = 8.5 m is the longest comfortable path taken outright.
const start = { x: 1, y: 2 };
const goal = { x: 4, y: 6 };
const run = () => searchTiers(prep, start, goal, Q, settled, 0.3);

describe('searchTiers', () => {
  beforeEach(() => {
    calls.length = 0;
    for (const k of Object.keys(answers)) delete answers[k];
  });

  it('takes a comfortable path up to 1.5 × the straight line + 1 m without asking the tight search', () => {
    answers.comfortable = path(8.5);
    answers.tight = path(4.9);
    expect(run()).toMatchObject({ ok: true, tier: 'comfortable' });
    expect(calls).toEqual(['comfortable']);
    answers.comfortable = path(8);
    calls.length = 0;
    run();
    expect(calls).toEqual(['comfortable']);
  });

  it('a longer comfortable path loses to a tight one it exceeds by more than 1.5 × + 1 m, and keeps it at the bound', () => {
    answers.comfortable = path(9);
    answers.tight = path(5);
    expect(run()).toMatchObject({ ok: true, tier: 'tight' });
    expect(calls).toEqual(['comfortable', 'tight']);
    answers.comfortable = path(10);
    answers.tight = path(6);
    expect(run()).toMatchObject({ ok: true, tier: 'comfortable' });
    answers.comfortable = path(10.01);
    expect(run()).toMatchObject({ ok: true, tier: 'tight' });
    answers.tight = fail('no-path');
    expect(run()).toMatchObject({ ok: true, tier: 'comfortable' });
  });

  it('looks at narrow places only when a search found no path, not when start or goal is blocked', () => {
    answers.look = path(3);
    answers.comfortable = fail('goal-blocked');
    answers.tight = fail('goal-blocked');
    expect(run()).toMatchObject({ ok: false });
    expect(calls).toEqual(['comfortable', 'tight']);
    for (const [c, t] of [['no-path', 'goal-blocked'], ['start-blocked', 'no-path'], ['no-path', 'no-path']] as const) {
      calls.length = 0;
      answers.comfortable = fail(c);
      answers.tight = fail(t);
      // With no narrow place on the look search's path, that path is a tight one.
      expect(run(), `${c}, ${t}`).toMatchObject({ ok: true, tier: 'tight', path: [{ x: 0, y: 0 }] });
      expect(calls).toEqual(['comfortable', 'tight', 'look']);
    }
    answers.look = fail('no-path');
    const none = run();
    expect(none.ok).toBe(false);
    expect(!none.ok && none.result.code).toBe('no-path');
  });
});
