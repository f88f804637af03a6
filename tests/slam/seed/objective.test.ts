import { describe, expect, it } from 'vitest';
import { allocCorrespondences, anisotropicPrior, evaluateObjective, type ResidualKind } from '../../../src/slam/seed/objective.js';
import { Rng } from '../../../src/core/rng.js';

function randomCorrespondences(kind: ResidualKind, rng: Rng, n = 40) {
  const c = allocCorrespondences(n);
  c.n = n;
  for (let i = 0; i < n; i++) {
    c.q[2 * i] = rng.uniform(-5, 5);
    c.q[2 * i + 1] = rng.uniform(-5, 5);
    if (kind === 'point') {
      c.target[2 * i] = rng.uniform(-5, 5);
      c.target[2 * i + 1] = rng.uniform(-5, 5);
    } else {
      const a = rng.uniform(-Math.PI, Math.PI);
      c.target[2 * i] = Math.cos(a);
      c.target[2 * i + 1] = Math.sin(a);
      c.rho[i] = rng.uniform(0, 5);
    }
    c.w[i] = rng.uniform(0.5, 2);
  }
  return c;
}

describe('seed objective (thesis 6.4)', () => {
  for (const kind of ['point', 'line'] as const) {
    for (const withPrior of [false, true]) {
      it(`${kind} residuals${withPrior ? ' + odometry prior' : ''}: gradient and Hessian match central differences`, () => {
        const rng = new Rng(kind === 'point' ? 11 : 12);
        const c = randomCorrespondences(kind, rng);
        const prior = withPrior ? anisotropicPrior(0.3, -0.2, 0.1, 0.4, 0.05, 0.01, 0.02) : undefined;
        for (let trial = 0; trial < 5; trial++) {
          const x = [rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-Math.PI, Math.PI)] as const;
          const e = evaluateObjective(kind, c, x[0], x[1], x[2], prior);
          const h = 1e-5;
          for (let k = 0; k < 3; k++) {
            const xp = [...x], xm = [...x];
            xp[k]! += h;
            xm[k]! -= h;
            const ep = evaluateObjective(kind, c, xp[0]!, xp[1]!, xp[2]!, prior);
            const em = evaluateObjective(kind, c, xm[0]!, xm[1]!, xm[2]!, prior);
            const g = (ep.value - em.value) / (2 * h);
            expect(e.grad[k]!).toBeCloseTo(g, 3 - Math.round(Math.log10(Math.max(1, Math.abs(g)))));
            for (let j = 0; j < 3; j++) {
              const hn = (ep.grad[j]! - em.grad[j]!) / (2 * h);
              expect(Math.abs(e.hess[3 * j + k]! - hn)).toBeLessThan(1e-4 * Math.max(1, Math.abs(hn)));
            }
          }
        }
      });
    }
  }

  it('is the squared distance of the placed measured point to the map point (a true rotation)', () => {
    // Measured point 1 m ahead; robot at (2, 3) facing +y puts it at (2, 4).
    const c = allocCorrespondences(1);
    c.n = 1;
    c.q.set([1, 0]);
    c.target.set([2, 4]);
    c.w[0] = 1;
    expect(evaluateObjective('point', c, 2, 3, Math.PI / 2).value).toBeCloseTo(0, 12);
    // The thesis's printed matrix [[cos, −sin], [−sin, cos]] would not be zero here for θ ≠ 0.
    expect(evaluateObjective('point', c, 2, 3, 0).value).toBeCloseTo(2, 12);
  });
});
