import { describe, expect, it } from 'vitest';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseCarmenText } from '../../src/io/carmen/index.js';
import { getPreset } from '../../src/scene/presets.js';

const root = join(import.meta.dirname, '..', '..');
const dir = mkdtempSync(join(tmpdir(), 'rumbo-sim-open-'));

function rumbo(...args: string[]) {
  const r = spawnSync(process.execPath, [join(root, 'bin', 'rumbo.js'), ...args], { cwd: root, encoding: 'utf8', timeout: 60_000 });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

function file(name: string, text: string): string {
  const p = join(dir, name);
  writeFileSync(p, text);
  return p;
}

describe('rumbo sim --commands (open loop)', () => {
  const cmds = file(
    'cmds.json',
    JSON.stringify([
      { t: 0, left: 0.2, right: 0.2 },
      { t: 2, left: -0.1, right: 0.1 },
      { t: 3, left: 0, right: 0 },
    ]),
  );

  it('runs a preset, prints the result JSON and writes a CARMEN log', async () => {
    const log = join(dir, 'run.clf');
    const r = rumbo('sim', '--scene', 'seed-floor', '--commands', cmds, '--seed', '7', '--max-seconds', '4', '--log', log);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const res = JSON.parse(r.stdout);
    expect(res).toMatchObject({ scene: 'seed-floor', seed: 7, outcome: 'stopped', simSeconds: 4, collisions: 0, scans: 20 });
    expect(res.pathLengthM).toBeGreaterThan(0.3);
    expect(res.pathLengthM).toBeLessThan(0.45); // 2 s at ≤ 0.2 m/s, then turning in place
    expect(res.wallSeconds).toBeGreaterThan(0);
    const start = getPreset('seed-floor')!.start;
    expect(res.finalTruePose.x - start.x).toBeCloseTo(res.pathLengthM, 2);

    const recs = await parseCarmenText(readFileSync(log, 'utf8'));
    const count = (t: string) => recs.filter((x) => x.type === t).length;
    expect([count('ODOM'), count('ROBOTLASER1'), count('TRUEPOS')]).toEqual([20, 20, 20]);
    const lastTrue = recs.filter((x) => x.type === 'TRUEPOS').at(-1)!;
    if (lastTrue.type !== 'TRUEPOS') throw new Error();
    expect(lastTrue.truePose.x).toBeCloseTo(res.finalTruePose.x, 9);
    const laser = recs.find((x) => x.type === 'ROBOTLASER1')!;
    if (laser.type !== 'ROBOTLASER1') throw new Error();
    expect(laser.ranges.length).toBe(360);
    expect(laser.stamp).toBeCloseTo(0.2, 9);
  });

  it('reports a collision outcome and writes --out', () => {
    const out = join(dir, 'res.json');
    const fwd = file('fwd.json', JSON.stringify([{ t: 0, left: 0.3, right: 0.3 }]));
    const r = rumbo('sim', '--scene', 'seed-floor', '--commands', fwd, '--max-seconds', '20', '--out', out);
    expect(r.code).toBe(5);
    expect(r.stderr).toMatch(/collision.*exit 5 \(--allow collision to accept it\)/);
    expect(r.stdout).toBe('');
    expect(rumbo('sim', '--scene', 'seed-floor', '--commands', fwd, '--max-seconds', '20', '--out', out, '--allow', 'collision').code).toBe(0);
    const res = JSON.parse(readFileSync(out, 'utf8'));
    expect(res.outcome).toBe('collision');
    expect(res.collisions).toBe(1);
  });

  it('replays exactly for the same seed', () => {
    const a = JSON.parse(rumbo('sim', '--scene', 'office', '--commands', cmds, '--seed', '3').stdout);
    const b = JSON.parse(rumbo('sim', '--scene', 'office', '--commands', cmds, '--seed', '3').stdout);
    expect(b.finalOdometryPose).toEqual(a.finalOdometryPose);
    expect(a.simSeconds).toBe(3); // default duration: the last command's t
  });

  it('logs swept scans with realistic noise (the presets\' default) unless told not to, and says so in the log', async () => {
    const timings = async (...extra: string[]): Promise<number[]> => {
      const log = join(dir, `timing${extra.join('')}.clf`);
      expect(rumbo('sim', '--scene', 'seed-floor', '--commands', cmds, '--max-seconds', '1', '--log', log, ...extra).code).toBe(0);
      const recs = await parseCarmenText(readFileSync(log, 'utf8'));
      return recs.flatMap((r) => (r.type === 'ROBOTLASER1' ? [r.timing?.timeIncrement ?? 0] : []));
    };
    expect(new Set(await timings())).toEqual(new Set([0.2 / 360]));
    expect(new Set(await timings('--no-motion-distortion'))).toEqual(new Set([0]));
    const both = rumbo('sim', '--scene', 'seed-floor', '--commands', cmds, '--motion-distortion', '--no-motion-distortion');
    expect(both.code).toBe(2);
    expect(both.stderr).toMatch(/^rumbo sim: --motion-distortion and --no-motion-distortion: give one of them\n$/);
  });

  it.each([
    ['a scene with a bad wall', () => ['--scene', file('bad.json', '{"walls": [[0, 0, 1, "a"]], "start": {"x": 5, "y": 5}, "goal": {"x": 1, "y": 1}}'), '--commands', cmds], /bad\.json: walls\[0\]\[3\]: expected a number$/],
    ['a missing scene', () => ['--scene', join(dir, 'nope.json'), '--commands', cmds], /nope\.json: no such file/],
    ['a command file with a syntax error', () => ['--scene', 'maze', '--commands', file('c1.json', '[{"t": 0,\n "left": 1 "right": 1}]')], /c1\.json: JSON syntax error at line 2, column 12/],
    ['a command with a missing field', () => ['--scene', 'maze', '--commands', file('c2.json', '[{"t": 0, "left": 0.1}]')], /c2\.json: \[0\]\.right: missing$/],
    ['commands going back in time', () => ['--scene', 'maze', '--commands', file('c3.json', '[{"t": 2, "left": 0, "right": 0}, {"t": 1, "left": 0, "right": 0}]')], /c3\.json: \[1\]\.t: times must not decrease \(1 after 2\)$/],
    ['a bad seed', () => ['--scene', 'maze', '--commands', cmds, '--seed', 'x'], /--seed: expected an integer/],
    ['no --scene', () => ['--commands', cmds], /--scene <file\|preset> is required/],
  ])('exits non-zero with one clear line for %s', (_what, argv, pattern) => {
    const r = rumbo('sim', ...argv());
    expect(r.code).not.toBe(0);
    expect(r.stdout).toBe('');
    const lines = r.stderr.trimEnd().split('\n');
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(/^rumbo sim: /);
    expect(lines[0]).toMatch(pattern);
    expect(r.stderr).not.toMatch(/\n\s+at /); // no stack trace
  });
});
