/**
 * Every command-line probe of issue 15 ("hostile and clumsy input"), rerun: each ends with one
 * line on stderr naming the problem and a non-zero exit, no stack trace, and nothing that
 * existed before the command is changed by it. The 1 GB bombs of the issue are scaled down to
 * what trips the same limits (src/core/limits.ts), so the suite stays fast.
 */
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { beforeAll, describe, expect, it } from 'vitest';
import { MIN_INFLATE_CHECK_BYTES } from '../../src/core/limits.js';
import { GRID_PARAMS_EXAMPLE, SEED_PARAMS_EXAMPLE } from '../../src/cli/commands/slam.js';

const root = join(import.meta.dirname, '..', '..');
const dir = mkdtempSync(join(tmpdir(), 'rumbo-hostile-'));

interface Run {
  code: number;
  stdout: string;
  stderr: string;
}

/** rumbo in a child process (async, so the probes of one test run side by side). */
function rumbo(...args: string[]): Promise<Run> {
  return new Promise((ok) => {
    const p = spawn(process.execPath, [join(root, 'bin', 'rumbo.js'), ...args], { cwd: dir });
    let stdout = '';
    let stderr = '';
    p.stdout.on('data', (b: Buffer) => (stdout += b.toString()));
    p.stderr.on('data', (b: Buffer) => (stderr += b.toString()));
    const timer = setTimeout(() => p.kill('SIGKILL'), 60_000);
    p.on('close', (code) => {
      clearTimeout(timer);
      ok({ code: code ?? -1, stdout, stderr });
    });
  });
}

/** The probe's promise: exit 2, exactly one line on stderr matching `message`, no trace. */
function refused(r: Run, message: RegExp): void {
  expect(r.stderr.trimEnd().split('\n'), r.stderr).toHaveLength(1);
  expect(r.stderr.trimEnd()).toMatch(message);
  expect(r.stderr).not.toMatch(/\n\s+at |internal error/);
  expect(r.code, r.stderr).toBe(2);
}

const write = (name: string, data: string | Uint8Array): string => {
  const p = join(dir, name);
  writeFileSync(p, data);
  return p;
};
const scene = (patch: Record<string, unknown>, h = 5): string =>
  JSON.stringify({ walls: [[-h, -h, h, -h], [h, -h, h, h], [h, h, -h, h], [-h, h, -h, -h]], start: { x: 0, y: 0 }, goal: { x: 1, y: 1 }, ...patch });

let log = '';
let corrected = '';
beforeAll(async () => {
  write('cmds.json', JSON.stringify([{ t: 0, left: 0.1, right: 0.1 }, { t: 2, left: 0, right: 0 }]));
  const r = await rumbo('sim', '--scene', 'seed-floor', '--commands', 'cmds.json', '--max-seconds', '3', '--log', 'run.clf', '-q');
  expect(r.code).toBe(0);
  log = readFileSync(join(dir, 'run.clf'), 'utf8');
  corrected = log.split('\n').filter((l) => !l.startsWith('TRUEPOS')).join('\n');
  write('corrected.clf', corrected);
  write('room.clf', log);
  mkdirSync(join(dir, 'results'));
}, 60_000);

/** The log with the `field`-th field from the end of its `n`-th ROBOTLASER1 line set to `value`. */
function editScan(n: number, fromEnd: number, value: string): string {
  let k = 0;
  return log
    .split('\n')
    .map((l) => {
      if (!l.startsWith('ROBOTLASER1') || ++k !== n) return l;
      const t = l.split(' ');
      t[t.length - fromEnd] = value;
      return t.join(' ');
    })
    .join('\n');
}

describe('unbounded work from tiny input', () => {
  it('scenes: a 2 km box, walls and a start at 1e308, rates of 1e-300, 1e300 and 0.001 Hz, /dev/zero', async () => {
    const cases: [string, RegExp][] = [
      [write('box1000.json', scene({}, 1000)), /the walls, start and goal span 2000 m × 2000 m; rumbo takes scenes up to 1000 m on a side$/],
      [write('wall.json', scene({ walls: [[0, 0, 1, 0], [1e308, 0, 1e308, 1]] })), /walls\[1\]\[0\]: 1e\+308 m is farther from the origin than rumbo takes \(±100000 m\)/],
      [write('start.json', scene({ start: { x: 1e308, y: 0 } })), /start\.x: 1e\+308 m is farther from the origin/],
      [write('slow.json', scene({ lidar: { rateHz: 1e-300 } })), /lidar\.rateHz: must be a number in 1\.\.50 Hz, got 1e-300$/],
      [write('fast.json', scene({ lidar: { rateHz: 1e300 } })), /lidar\.rateHz: must be a number in 1\.\.50 Hz, got 1e\+300$/],
      [write('mhz.json', scene({ lidar: { rateHz: 0.001 } })), /lidar\.rateHz: must be a number in 1\.\.50 Hz, got 0\.001$/],
      ['/dev/zero', /^rumbo sim: \/dev\/zero: too large for a scene file: more than 16777216 bytes \(at most 16777216\)$/],
    ];
    const runs = await Promise.all(cases.map(([s]) => rumbo('sim', '--scene', s, '--max-seconds', '30', '-q')));
    runs.forEach((r, i) => refused(r, cases[i]![1]));
    refused(await rumbo('sim', '--scene', 'seed-floor', '--max-seconds', '1e300', '-q'), /--max-seconds: expected a number > 0 and at most 86400, got '1e300'$/);
    // Open loop reads the same scene the same way.
    refused(await rumbo('sim', '--scene', 'mhz.json', '--commands', 'cmds.json', '--max-seconds', '30'), /lidar\.rateHz: must be a number in 1\.\.50 Hz/);
  }, 120_000);

  it('a 500 m box with the goal a metre away runs to the goal (the reference path and the oracle map follow the robot, not the box); a goal across a 998 m box is driven toward', async () => {
    const r = await rumbo('sim', '--scene', write('box500.json', scene({}, 250)), '--slam', 'oracle', '-q');
    expect(r.code, r.stderr).toBe(0);
    const out = JSON.parse(r.stdout) as { outcome: string; shortestPathM: number };
    expect(out.outcome).toBe('reached');
    expect(out.shortestPathM).toBeCloseTo(Math.SQRT2, 2);
    // Corner to corner of a 998 m box: the grid planner plans through a window that moves with
    // the robot (it used to allocate and search the whole box at 10 cm on every replan).
    const far = scene({ start: { x: -498, y: -498 }, goal: { x: 498, y: 498 } }, 499);
    const t = await rumbo('sim', '--scene', write('far.json', far), '--max-seconds', '60', '-q');
    expect(t.code, t.stderr).toBe(4);
    const to = JSON.parse(t.stdout) as { outcome: string; finalGoalDistanceM: number; shortestPathM: number | null };
    expect(to.outcome).toBe('timeout');
    expect(996 * Math.SQRT2 - to.finalGoalDistanceM).toBeGreaterThan(12);
  }, 120_000);

  it('logs: a gzip of zeros, a gzip bomb of newlines, a cut gzip (slam and log corrupt)', async () => {
    write('zeros.gz', gzipSync(Buffer.alloc(2 << 20)));
    write('newlines.gz', gzipSync(Buffer.alloc(MIN_INFLATE_CHECK_BYTES + (8 << 20), 0x0a), { level: 9 }));
    const gz = gzipSync(corrected);
    write('cut.clf.gz', gz.subarray(0, gz.length >> 1));
    const [zeros, bomb, cutSlam, cutCorrupt] = await Promise.all([
      rumbo('slam', '--log', 'zeros.gz', '-q'),
      rumbo('slam', '--log', 'newlines.gz', '-q'),
      rumbo('slam', '--log', 'cut.clf.gz', '-q'),
      rumbo('log', 'corrupt', '--in', 'cut.clf.gz', '--out', 'cut-out.clf', '-q'),
    ]);
    refused(zeros, /zeros\.gz: line 1: longer than 1048576 characters without a line break: not a CARMEN log line/);
    refused(bomb, /newlines\.gz: line \d+: the gzip data inflates more than 200×/);
    refused(cutSlam, /cut\.clf\.gz: line \d+: the gzip data ends early \(the file was cut short/);
    refused(cutCorrupt, /cut\.clf\.gz: line \d+: the gzip data ends early/);
    expect(existsSync(join(dir, 'cut-out.clf'))).toBe(false);
  }, 120_000);

  it('--params: a 0 m cell, a string, a value out of range, an unknown name are refused; the help examples work on both engines', async () => {
    const [zero, text, huge, unknown, seed, grid] = await Promise.all([
      rumbo('slam', '--log', 'room.clf', '--params', '{"gridResolutionM":0}', '-q'),
      rumbo('slam', '--log', 'room.clf', '--engine', 'grid', '--params', '{"resolution":"fine"}', '-q'),
      rumbo('slam', '--log', 'room.clf', '--engine', 'grid', '--params', '{"matchPoints":1e12}', '-q'),
      rumbo('slam', '--log', 'room.clf', '--params', '{"maxIterations":10}', '-q'),
      rumbo('slam', '--log', 'room.clf', '--engine', 'seed', '--params', SEED_PARAMS_EXAMPLE, '-q'),
      rumbo('slam', '--log', 'room.clf', '--engine', 'grid', '--params', GRID_PARAMS_EXAMPLE, '-q'),
    ]);
    refused(zero, /--params: seed SLAM parameter 'gridResolutionM' must be a number in 0\.02\.\.1, got 0/);
    refused(text, /--params: grid SLAM parameter 'resolution' must be a number in 0\.02\.\.1, got 'fine'/);
    refused(huge, /'matchPoints' must be an integer in 10\.\.5000, got 1000000000000/);
    refused(unknown, /unknown seed SLAM parameter 'maxIterations'/);
    for (const r of [seed, grid]) {
      expect(r.code, r.stderr).toBe(0);
      expect(r.stdout.split('\n').filter((l) => /^\d/.test(l)).length).toBe(log.split('\n').filter((l) => l.startsWith('ROBOTLASER1')).length);
    }
    const help = (await rumbo('help', 'slam')).stdout;
    expect(help).toContain(`--engine seed --params '${SEED_PARAMS_EXAMPLE}'`);
    expect(help).toContain(`--engine grid --params '${GRID_PARAMS_EXAMPLE}'`);
  }, 120_000);
});

describe('lost data', () => {
  it('log corrupt --in X --out X is refused and X is untouched; a rejected input leaves an existing --out as it was', async () => {
    write('x.clf', corrected);
    write('keep.clf', 'precious\n');
    write('bad.clf', `${corrected}\nFLASER 3 1 2 zz 0 0 0 0 0 0 1 h 1\n`);
    const [same, bad, slamSame, sameFaults, badFaults, allLost] = await Promise.all([
      rumbo('log', 'corrupt', '--in', 'x.clf', '--out', 'x.clf', '-q'),
      rumbo('log', 'corrupt', '--in', 'bad.clf', '--out', 'keep.clf', '-q'),
      rumbo('slam', '--log', 'x.clf', '--out', './x.clf', '-q'),
      rumbo('log', 'corrupt', '--in', 'x.clf', '--out', 'x.clf', '--faults', 'real', '-q'),
      rumbo('log', 'corrupt', '--in', 'bad.clf', '--out', 'keep.clf', '--faults', 'real', '-q'),
      rumbo('log', 'corrupt', '--in', 'x.clf', '--out', 'keep.clf', '--drop-rate', '0.99', '-q'),
    ]);
    refused(same, /--out x\.clf is the same file as --in x\.clf: rumbo never writes over its input/);
    refused(sameFaults, /--out x\.clf is the same file as --in x\.clf/);
    refused(badFaults, /bad\.clf: line \d+: FLASER: field 'range\[2\]'/);
    // A log no reader takes is not written either.
    refused(allLost, /x\.clf: the faults lost every scan \(\d+ of \d+\); lower --drop-rate or --kidnap-rate$/);
    refused(slamSame, /--out \.\/x\.clf is the same file as --log x\.clf/);
    expect(readFileSync(join(dir, 'x.clf'), 'utf8')).toBe(corrected);
    refused(bad, /bad\.clf: line \d+: FLASER: field 'range\[2\]': expected a number, got 'zz'/);
    expect(readFileSync(join(dir, 'keep.clf'), 'utf8')).toBe('precious\n');
    // No temporary file is left beside the outputs.
    expect(readdirSync(dir).filter((f) => f.endsWith('.tmp'))).toEqual([]);
  }, 120_000);

  it('a scene name with a line break cannot inject a record into the log it names', async () => {
    write('evil.json', scene({ name: 'evil\nTRUEPOS 0 0 0 0 0 0 0 nohost 0\r\nODOM 1 2 3' }));
    const sim = await rumbo('sim', '--scene', 'evil.json', '--commands', 'cmds.json', '--log', 'evil.clf', '-q');
    expect(sim.code, sim.stderr).toBe(0);
    const lines = readFileSync(join(dir, 'evil.clf'), 'utf8').split('\n');
    expect(lines[0]).toMatch(/^# rumbo sim open loop: scene evil\.json \(evil\\nTRUEPOS 0 0 0 0 0 0 0 nohost 0\\r\\nODOM 1 2 3\)/);
    expect(lines.filter((l) => l.startsWith('TRUEPOS 0 0 0 0'))).toEqual([]);
    const slam = await rumbo('slam', '--log', 'evil.clf', '-q');
    expect(slam.code, slam.stderr).toBe(0);
  }, 120_000);

  it('nan and inf poses, stamps and ranges are refused with line and field; --lenient skips and counts them', async () => {
    write('nanpose.clf', editScan(3, 14, 'nan'));
    write('infstamp.clf', editScan(3, 3, 'inf'));
    write('infrange.clf', editScan(2, 17, 'inf'));
    const [pose, grid, stamp, range, lenient, evalLog] = await Promise.all([
      rumbo('slam', '--log', 'nanpose.clf', '-q'),
      rumbo('slam', '--log', 'nanpose.clf', '--engine', 'grid', '-q'),
      rumbo('slam', '--log', 'infstamp.clf', '-q'),
      rumbo('slam', '--log', 'infrange.clf', '-q'),
      rumbo('slam', '--log', 'nanpose.clf', '--lenient', '-q'),
      rumbo('eval', '--log', 'nanpose.clf', '--est', 'odometry'),
    ]);
    for (const r of [pose, grid, evalLog]) refused(r, /nanpose\.clf: line \d+: ROBOTLASER1: field 'laser_pose_x': expected a finite number, got 'nan' \(--lenient skips such lines\)$/);
    refused(stamp, /field 'ipc_timestamp': expected a finite number, got 'inf'/);
    refused(range, /field 'range\[\d+\]': expected a finite number, got 'inf'/);
    expect(lenient.code, lenient.stderr).toBe(0);
    expect(lenient.stderr).toMatch(/^rumbo slam: warning: nanpose\.clf: skipped 1 unreadable line \(first: line \d+: ROBOTLASER1: field 'laser_pose_x'/);
    expect(lenient.stdout).not.toMatch(/NaN/);
  }, 120_000);

  it('eval refuses a non-finite estimate; an empty or scan-less log is an error; stamps going backwards are warned', async () => {
    const est = await rumbo('slam', '--log', 'room.clf', '-q');
    write('est.tsv', est.stdout.replace(/\n1\t([\d.]+)\t[-\d.]+/, '\n1\t$1\tNaN'));
    write('empty.clf', '');
    write('noscans.clf', log.split('\n').filter((l) => !l.startsWith('ROBOTLASER1')).join('\n'));
    let k = 0;
    write('backwards.clf', log.split('\n').map((l) => (l.startsWith('ROBOTLASER1') && ++k === 5 ? l.replace(/ ([\d.]+) rumbo-sim [\d.]+$/, ' 0.05 rumbo-sim 0.05') : l)).join('\n'));
    const [nan, empty, none, back] = await Promise.all([
      rumbo('eval', '--log', 'room.clf', '--est', 'est.tsv'),
      rumbo('slam', '--log', 'empty.clf'),
      rumbo('slam', '--log', 'noscans.clf'),
      rumbo('slam', '--log', 'backwards.clf', '-q'),
    ]);
    refused(nan, /est\.tsv: line 3: field 'x': expected a finite number, got 'NaN'/);
    refused(empty, /empty\.clf: no laser scans \(FLASER or ROBOTLASER1 lines\) in the log$/);
    refused(none, /noscans\.clf: no laser scans/);
    expect(back.code).toBe(0);
    expect(back.stderr).toMatch(/^rumbo slam: warning: backwards\.clf: stamps go backwards 1 time \(first at line \d+: ROBOTLASER1 at 0\.05 s after [\d.]+ s\)/);
  }, 120_000);

  it('directories and unwritable paths, as inputs or outputs of every command that writes, get one line', async () => {
    const probes: [string[], RegExp][] = [
      [['sim', '--scene', 'seed-floor', '--commands', 'cmds.json', '--log', 'results/'], /--log results\/: is a directory; give a file name inside it$/],
      [['sim', '--scene', 'seed-floor', '--commands', 'cmds.json', '--out', 'results'], /--out results: is a directory/],
      [['sim', '--scene', 'seed-floor', '--max-seconds', '1', '--mcap', 'results/x.mcap/'], /--mcap results\/x\.mcap\/: is a directory|expected a \.mcap file name/],
      [['slam', '--log', 'room.clf', '--out', 'results/'], /--out results\/: is a directory/],
      [['slam', '--log', 'room.clf', '--map', 'nowhere/m.yaml'], /--map nowhere\/m\.yaml: the directory nowhere does not exist$/],
      [['slam', '--log', 'results'], /results: is a directory, not a log$/],
      [['log', 'corrupt', '--in', 'corrected.clf', '--out', 'results'], /--out results: is a directory/],
      [['log', 'poses', '--in', 'room.clf', '--out', 'results/'], /--out results\/: is a directory/],
      [['lds', 'decode', 'room.clf', '--scans', 'results/'], /--scans results\/: is a directory/],
      [['eval', '--log', 'room.clf', '--est', 'results'], /results: is a directory$/],
      [['slam', '--log', 'room.clf', '--out', '/proc/version'], /--out \/proc\/version: cannot (be written|create a file in \/proc)/],
      [['sim', '--scene', 'results'], /results: is a directory \(and not a preset/],
    ];
    const runs = await Promise.all(probes.map(([a]) => rumbo(...a, ...(a[0] === 'sim' || a[0] === 'slam' || a[1] === 'corrupt' ? ['-q'] : []))));
    runs.forEach((r, i) => refused(r, probes[i]![1]));
    expect(statSync(join(dir, 'results')).isDirectory()).toBe(true);
    expect(readdirSync(join(dir, 'results'))).toEqual([]);
  }, 120_000);
});
