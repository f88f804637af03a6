// The mission metrics the panel and `rumbo sim` print, counted by hand on a short made-up run.
import { describe, expect, it } from 'vitest';
import { MetricsCounter } from '../../src/pilot/metrics.js';

describe('Pilot metrics', () => {
  it('count path, contacts, SLAM time and errors from the truth when there is one', () => {
    const m = new MetricsCounter();
    // A simulator reused from an earlier run already counted 5 contacts.
    m.addStep(4, { x: 0, y: 0, theta: 0 }, { pose: { x: 0, y: 0, theta: 0 }, collisions: 5 });
    m.addStep(6, { x: 1, y: 0, theta: 0 }, { pose: { x: 3, y: 4, theta: 0 }, collisions: 5 });
    m.addStep(2, { x: 1, y: 2, theta: 0 }, { pose: { x: 3, y: 5, theta: 0 }, collisions: 7 });
    m.addSafetyIntervention();
    m.addSafetyIntervention();
    m.addStuckReplan();
    expect(m.stepCount).toBe(3);
    expect(m.collisions).toBe(2);
    const s = m.snapshot(1.5, { x: 6, y: 9 }, { x: 1, y: 2, theta: 0 }, { x: 1, y: 5, theta: 0 }, { x: 3, y: 5, theta: 0 });
    expect(s).toEqual({
      time: 1.5,
      steps: 3,
      collisions: 2,
      pathLengthM: 6, // 5 + 1 along the truth, not the estimate's 1 + 2
      goalDistanceM: 5, // truth (3, 5) → goal (6, 9)
      estGoalDistanceM: Math.hypot(5, 7),
      slamMsMean: 4,
      safetyInterventions: 2,
      stuckReplans: 1,
      poseErrorM: Math.hypot(2, 3),
      odometryErrorM: 2,
    });
  });

  it('fall back to the estimate without ground truth, and to no goal distance without a goal', () => {
    const m = new MetricsCounter();
    m.addStep(1, { x: 1, y: 0, theta: 0 });
    m.addStep(3, { x: 1, y: 2, theta: 0 });
    m.addStep(5, { x: 2.5, y: 4, theta: 0 });
    const s = m.snapshot(0.6, { x: 2.5, y: 0 }, { x: 2.5, y: 4, theta: 0 }, { x: 9, y: 9, theta: 0 }, undefined);
    expect(s.pathLengthM).toBeCloseTo(4.5, 12);
    expect(s.goalDistanceM).toBe(4);
    expect(s.estGoalDistanceM).toBe(4);
    expect(s.collisions).toBe(0);
    expect(s.slamMsMean).toBe(3);
    expect('poseErrorM' in s).toBe(false);
    expect('odometryErrorM' in s).toBe(false);
    const none = m.snapshot(0.6, null, { x: 2.5, y: 4, theta: 0 }, { x: 0, y: 0, theta: 0 }, { x: 1, y: 4, theta: 0 });
    expect(none.goalDistanceM).toBe(Infinity);
    expect(none.estGoalDistanceM).toBe(Infinity);
  });
});
