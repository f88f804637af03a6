import { describe, expect, it } from 'vitest';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { runClosedLoop } from '../../src/cli/sim-closed.js';
import { CliError } from '../../src/cli/errors.js';

describe('rumbo sim (closed loop)', () => {
  const dir = mkdtempSync(join(tmpdir(), 'rumbo-sim-closed-'));
  it('writes the result JSON with every field, and a CARMEN log', async () => {
    const out = join(dir, 'r.json');
    const log = join(dir, 'r.clf');
    const code = await runClosedLoop(['--scene', 'enclosed-goal', '--planner', 'grid', '--slam', 'oracle', '--seed', '4', '--out', out, '--log', log, '--quiet']);
    expect(code).toBe(3); // unreachable
    expect(await runClosedLoop(['--scene', 'enclosed-goal', '--slam', 'oracle', '--seed', '4', '--out', out, '--allow', 'timeout,unreachable', '--quiet'])).toBe(0);
    const r = JSON.parse(readFileSync(out, 'utf8')) as Record<string, unknown>;
    for (const k of ['scene', 'seed', 'planner', 'slam', 'outcome', 'reason', 'simSeconds', 'wallSeconds', 'collisions', 'pathLengthM', 'shortestPathM', 'finalGoalDistanceM', 'ateRmseM', 'odometryAteRmseM'])
      expect(r, k).toHaveProperty(k);
    expect(r.outcome).toBe('unreachable');
    expect(r.shortestPathM).toBeNull();
    expect(r.seed).toBe(4);
    const text = readFileSync(log, 'utf8');
    expect(text.split('\n').filter((l) => l.startsWith('TRUEPOS')).length).toBeGreaterThan(10);
  });
  it('a bad scene is one clear CliError naming the file and the field', async () => {
    const bad = join(dir, 'bad.json');
    writeFileSync(bad, JSON.stringify({ format: 'rumbo-scene', version: 1, walls: [[0, 0, 1, 'x']], start: { x: 0, y: 0, theta: 0 }, goal: { x: 1, y: 1 } }));
    await expect(runClosedLoop(['--scene', bad])).rejects.toThrow(CliError);
    await expect(runClosedLoop(['--scene', bad])).rejects.toThrow(/bad\.json: walls\[0\]\[3\]: expected a number/);
    await expect(runClosedLoop(['--scene', 'seed-floor', '--planner', 'astar'])).rejects.toThrow(/--planner: expected one of bug, grid/);
    await expect(runClosedLoop(['--scene', 'seed-floor', '--max-seconds', '-1'])).rejects.toThrow(/--max-seconds/);
  });
});
