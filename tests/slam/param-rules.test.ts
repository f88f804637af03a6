import { describe, expect, it } from 'vitest';
import { inRange, type Range } from '../../src/core/limits.js';
import { DEFAULT_GRID_SLAM_PARAMS } from '../../src/slam/grid/params.js';
import { GRID_SLAM_PARAM_RULES } from '../../src/slam/grid/param-rules.js';
import { checkedParams, ruledPaths, SlamParamError, type ParamRule } from '../../src/slam/params-check.js';
import { DEFAULT_SEED_SLAM } from '../../src/slam/seed/params.js';
import { SEED_SLAM_PARAM_RULES } from '../../src/slam/seed/param-rules.js';
import { GRID_PARAMS_EXAMPLE, SEED_PARAMS_EXAMPLE } from '../../src/cli/commands/slam.js';
import { createSlam } from '../../src/slam/index.js';

const get = (o: object, path: string): unknown => path.split('.').reduce<unknown>((v, k) => (v as Record<string, unknown>)[k], o);

describe.each([
  ['seed', DEFAULT_SEED_SLAM, SEED_SLAM_PARAM_RULES],
  ['grid', DEFAULT_GRID_SLAM_PARAMS, GRID_SLAM_PARAM_RULES],
] as const)('%s SLAM parameter rules', (engine, defaults, rules) => {
  it('every parameter has a rule, every rule a parameter, and every default obeys its rule', () => {
    const paths = ruledPaths(defaults);
    expect(Object.keys(rules).sort()).toEqual(paths.sort());
    for (const p of paths) {
      const rule = rules[p] as ParamRule;
      const v = get(defaults, p);
      if ('oneOf' in rule) expect(rule.oneOf, p).toContain(v);
      else expect(inRange(v as number, rule as Range), `${p} = ${String(v)}`).toBe(true);
    }
  });

  it('refuses values just outside each range, a string for a number, and a fraction for a count', () => {
    for (const [p, rule] of Object.entries(rules)) {
      if ('oneOf' in rule) continue;
      const opt = (v: unknown): Record<string, unknown> => p.split('.').reduceRight<unknown>((acc, k) => ({ [k]: acc }), v) as Record<string, unknown>;
      const bad = [rule.max + Math.max(1, Math.abs(rule.max)), 'x', null, ...(rule.min > -Infinity ? [rule.min - Math.max(1, Math.abs(rule.min))] : []), ...(rule.integer ? [rule.min + 0.5] : [])];
      for (const b of bad) expect(() => checkedParams<object>(engine, defaults, rules, opt(b)), `${p} = ${String(b)}`).toThrow(SlamParamError);
    }
  });
});

describe('checkedParams', () => {
  it('names the parameter, the range and the value; suggests the nearest name', () => {
    expect(() => createSlam('grid', { resolution: 0 })).toThrow("grid SLAM parameter 'resolution' must be a number in 0.02..1, got 0");
    expect(() => createSlam('seed', { features: { clustering: { minPoint: 3 } } })).toThrow("unknown seed SLAM parameter 'features.clustering.minPoint' (did you mean 'minPoints'?)");
    expect(() => createSlam('seed', { priorEnabled: 'yes' })).toThrow("seed SLAM parameter 'priorEnabled' must be true or false, got 'yes'");
    expect(() => createSlam('grid', { odometry: 'sometimes' })).toThrow("grid SLAM parameter 'odometry' must be one of auto, use, ignore, got 'sometimes'");
  });

  it("the help's examples are accepted by their engines and change what they say", () => {
    const seed = checkedParams('seed SLAM', DEFAULT_SEED_SLAM, SEED_SLAM_PARAM_RULES, JSON.parse(SEED_PARAMS_EXAMPLE));
    expect(seed.reassociations).toBe(3);
    expect(seed.features.splitThresholdM).toBe(0.08);
    expect(seed.features.clustering).toEqual(DEFAULT_SEED_SLAM.features.clustering);
    const grid = checkedParams('grid SLAM', DEFAULT_GRID_SLAM_PARAMS, GRID_SLAM_PARAM_RULES, JSON.parse(GRID_PARAMS_EXAMPLE));
    expect([grid.resolution, grid.submapScans]).toEqual([0.1, 40]);
  });
});
