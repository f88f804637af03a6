import { beforeAll, describe, expect, it } from 'vitest';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { writeCarmen } from '../../src/io/carmen/format.js';
import type { CarmenRecord } from '../../src/io/carmen/types.js';
import { compose, type Pose2 } from '../../src/core/pose.js';
import { Rng } from '../../src/core/rng.js';
import { castScan, ROOM } from '../slam/seed/room.js';
import { readMcap } from '../io/mcap/mcap-reader.js';

const root = join(import.meta.dirname, '..', '..');

function rumbo(...args: string[]): { code: number; stdout: string; stderr: string } {
  const r = spawnSync(process.execPath, [join(root, 'bin', 'rumbo.js'), ...args], { cwd: root, encoding: 'utf8', timeout: 60_000 });
  return { code: r.status ?? -1, stdout: r.stdout, stderr: r.stderr };
}

let dir = '';
let scans = 0;

/** A "corrected" log of a drive around the synthetic room: 180-beam FLASER lines at the true poses. */
async function makeLog(path: string): Promise<void> {
  const rng = new Rng(5);
  const recs: CarmenRecord[] = [{ type: 'COMMENT', text: 'synthetic room drive' }, { type: 'PARAM', name: 'robot_use_laser', value: 'on' }];
  let t: Pose2 = { x: -2, y: -1.2, theta: 0 };
  for (let k = 0; k < 80; k++) {
    const step = k % 20 < 14 ? { x: 0.15, y: 0, theta: 0 } : { x: 0.03, y: 0, theta: Math.PI / 12 };
    if (k > 0) t = compose(t, step);
    const s = castScan(ROOM, t, 180, 0.01, rng, Math.PI, -Math.PI / 2);
    const ranges = s.ranges.map((r) => (Number.isNaN(r) ? 81.9 : r));
    recs.push({ type: 'FLASER', ranges, laserPose: t, odomPose: t, stamp: k * 0.2, host: 'sim', loggerStamp: k * 0.2 });
    recs.push({ type: 'OTHER', name: 'NEFF', fields: ['15'] });
  }
  scans = 80;
  let text = '';
  await writeCarmen(recs, (x) => { text += x; });
  writeFileSync(path, text);
}

beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'rumbo-cli-'));
  await makeLog(join(dir, 'room.log'));
});

describe('rumbo log corrupt → slam → eval', () => {
  it('runs the whole chain and SLAM beats odometry', () => {
    const c = rumbo('log', 'corrupt', '--in', join(dir, 'room.log'), '--out', join(dir, 'room-c.log.gz'), '--seed', '1');
    expect(c.code, c.stderr).toBe(0);
    const gz = readFileSync(join(dir, 'room-c.log.gz'));
    expect([gz[0], gz[1]]).toEqual([0x1f, 0x8b]);

    const s = rumbo('slam', '--log', join(dir, 'room-c.log.gz'), '--out', join(dir, 'poses.tsv'), '--map', join(dir, 'map.yaml'));
    expect(s.code, s.stderr).toBe(0);
    expect(s.stderr).toMatch(/slam seed: 80 scans/);
    const lines = readFileSync(join(dir, 'poses.tsv'), 'utf8').trim().split('\n');
    expect(lines[0]).toMatch(/^# index/);
    expect(lines).toHaveLength(scans + 1);
    expect(lines[1]!.split('\t')).toHaveLength(5);
    expect(readFileSync(join(dir, 'map.yaml'), 'utf8')).toMatch(/image: map.pgm/);
    expect(readFileSync(join(dir, 'map.pgm')).subarray(0, 2).toString()).toBe('P5');

    const es = rumbo('eval', '--log', join(dir, 'room-c.log.gz'), '--est', join(dir, 'poses.tsv'));
    const eo = rumbo('eval', '--log', join(dir, 'room-c.log.gz'), '--est', 'odometry');
    expect(es.code, es.stderr).toBe(0);
    expect(eo.code, eo.stderr).toBe(0);
    const js = JSON.parse(es.stdout), jo = JSON.parse(eo.stdout);
    expect(js.poses).toBe(scans);
    for (const k of ['local', 'revisit']) for (const q of ['trans', 'rot']) expect(Object.keys(js[k][q])).toEqual(['mean', 'std']);
    expect(js.ate.rmse).toBeLessThan(jo.ate.rmse);
    expect(js.local.rot.mean).toBeLessThan(jo.local.rot.mean);
  }, 120_000);

  it('reports a broken log line with file and line number, exit 2', () => {
    const bad = join(dir, 'bad.log');
    writeFileSync(bad, '# ok\nODOM 0 0 0 0 0 0 1 h 1\nFLASER 3 1 2 x 0 0 0 0 0 0 1 h 1\n');
    for (const args of [['slam', '--log', bad, '--out', join(dir, 'x.tsv')], ['log', 'corrupt', '--in', bad, '--out', join(dir, 'x.log')]]) {
      const r = rumbo(...args);
      expect(r.code).toBe(2);
      expect(r.stderr.trim()).toMatch(new RegExp(`bad.log: line 3: FLASER: field 'range\\[2\\]': expected a number, got 'x' \\(--lenient skips such lines\\)$`));
    }
  }, 60_000);

  it('eval explains a log without TRUEPOS and a poses file of the wrong length', () => {
    const r = rumbo('eval', '--log', join(dir, 'room.log'), '--est', 'odometry');
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/no TRUEPOS lines/);
    writeFileSync(join(dir, 'short.tsv'), '0\t0\t0\t0\t0\n');
    const s = rumbo('eval', '--log', join(dir, 'room-c.log.gz'), '--est', join(dir, 'short.tsv'));
    expect(s.code).toBe(2);
    expect(s.stderr).toMatch(/1 poses, but .* has 80 scans/);
    expect(existsSync(join(dir, 'room-c.log.gz'))).toBe(true);
  }, 60_000);

  it('rejects an unknown engine and bad numbers in one line', () => {
    const r = rumbo('slam', '--log', join(dir, 'room.log'), '--engine', 'magic');
    expect(r.code).toBe(2);
    expect(r.stderr.trim()).toBe("rumbo slam: --engine: expected one of seed, grid, got 'magic'");
    const c = rumbo('log', 'corrupt', '--in', join(dir, 'room.log'), '--out', join(dir, 'y.log'), '--trans', 'lots');
    expect(c.code).toBe(2);
    expect(c.stderr.trim()).toBe("rumbo log: --trans: expected a number in 0..1, got 'lots'");
  }, 60_000);

  it('writes TUM for evo (--format tum), eval reads it like the TSV, log poses writes the reference', () => {
    const log = join(dir, 'room-t.log');
    expect(rumbo('log', 'corrupt', '--in', join(dir, 'room.log'), '--out', log, '--seed', '2', '--quiet').code).toBe(0);
    const s = rumbo('slam', '--log', log, '--engine', 'grid', '--format', 'tum', '--out', join(dir, 'p.tum'), '--quiet');
    expect(s.code, s.stderr).toBe(0);
    expect(s.stderr).toBe('');
    const lines = readFileSync(join(dir, 'p.tum'), 'utf8').trimEnd().split('\n');
    expect(lines[0]).toBe('# timestamp tx ty tz qx qy qz qw');
    const data = lines.filter((l) => !l.startsWith('#'));
    expect(data).toHaveLength(scans);
    for (const l of data) {
      expect(l).toMatch(/^\S+( \S+){7}$/);
      expect(l.split(' ').slice(3, 6)).toEqual(['0', '0', '0']);
    }
    expect(rumbo('slam', '--log', log, '--engine', 'grid', '--out', join(dir, 'p.tsv'), '--quiet').code).toBe(0);
    const et = rumbo('eval', '--log', log, '--est', join(dir, 'p.tum'));
    const ev = rumbo('eval', '--log', log, '--est', join(dir, 'p.tsv'));
    expect(et.code, et.stderr).toBe(0);
    const jt = JSON.parse(et.stdout), jv = JSON.parse(ev.stdout);
    expect(jt.ate).toEqual(jv.ate);
    expect(jt.local).toEqual(jv.local);
    writeFileSync(join(dir, 'six.txt'), '1 2 3 4 5 6\n');
    const bad = rumbo('eval', '--log', log, '--est', join(dir, 'six.txt'));
    expect(bad.code).toBe(2);
    expect(bad.stderr.trim()).toMatch(/six\.txt: line 1: 6 fields: neither rumbo's TSV \(5: index stamp x y theta\) nor TUM \(8: timestamp tx ty tz qx qy qz qw\)$/);
    const ref = rumbo('log', 'poses', '--in', log, '--out', join(dir, 'truth.tum'));
    expect(ref.code, ref.stderr).toBe(0);
    const truth = readFileSync(join(dir, 'truth.tum'), 'utf8').split('\n').filter((l) => l && !l.startsWith('#'));
    expect(truth).toHaveLength(scans);
    expect(truth[5]!.split(' ')).toHaveLength(8);
  }, 120_000);

  it('--mcap writes the replayed log for Foxglove, with the TRUEPOS as ground truth', () => {
    const log = join(dir, 'room-m.log');
    expect(rumbo('log', 'corrupt', '--in', join(dir, 'room.log'), '--out', log, '--seed', '3', '--quiet').code).toBe(0);
    const out = join(dir, 'replay.mcap');
    const s = rumbo('slam', '--log', log, '--engine', 'grid', '--out', join(dir, 'm.tsv'), '--mcap', out);
    expect(s.code, s.stderr).toBe(0);
    expect(s.stderr).toMatch(/MCAP → .*replay\.mcap \(80 scans, \d+ maps, 80 true poses\)/);
    const f = readMcap(new Uint8Array(readFileSync(out)));
    expect(f.complete).toBe(true);
    const count = (t: string) => f.messages.filter((m) => m.topic === t).length;
    expect([count('/scan'), count('/odom'), count('/tf'), count('/slam/pose'), count('/ground_truth/pose'), count('/tf_static')]).toEqual([80, 80, 80, 80, 80, 1]);
    // 80 scans 0.2 s apart: 16 s of log, a map at most once a second (+ the final one).
    expect(count('/map')).toBeGreaterThanOrEqual(8);
    expect(count('/map')).toBeLessThanOrEqual(18);
    expect(count('/plan')).toBe(0);
    for (let i = 1; i < f.messages.length; i++) expect(f.messages[i]!.logTime >= f.messages[i - 1]!.logTime).toBe(true);
    // The estimate on /slam/pose is the online SLAM pose; the first true pose is anchored on it.
    const est = f.messages.filter((m) => m.topic === '/slam/pose')[0]!.msg as { pose: { position: { x: number } } };
    const tru = f.messages.filter((m) => m.topic === '/ground_truth/pose')[0]!.msg as { pose: { position: { x: number } } };
    expect(tru.pose.position.x).toBeCloseTo(est.pose.position.x, 9);
    const bad = rumbo('slam', '--log', log, '--mcap', join(dir, 'x.bag'));
    expect(bad.code).toBe(2);
    expect(bad.stderr.trim()).toBe("rumbo slam: --mcap: expected a .mcap file name, got '" + join(dir, 'x.bag') + "'");
  }, 120_000);
  it('log corrupt --faults: a named profile writes a log that eval scores, reproducibly, and says what it did', () => {
    const out = join(dir, 'room-f.log');
    const a = rumbo('log', 'corrupt', '--in', join(dir, 'room.log'), '--out', out, '--seed', '3', '--faults', 'stall,stream', '--stall-rate', '0.1', '--drop-rate', '0.05');
    expect(a.code, a.stderr).toBe(0);
    expect(a.stderr).toMatch(/log corrupt: \d+ scans \(\d+ lost\), seed 3; faults: .*\d+ stall/);
    const text = readFileSync(out, 'utf8');
    expect(text).toMatch(/# rumbo log corrupt --seed 3 .* --faults stall,stream --stall-rate 0.1 --drop-rate 0.05;/);
    const flaser = text.split('\n').filter((l) => l.startsWith('FLASER'));
    const truepos = text.split('\n').filter((l) => l.startsWith('TRUEPOS'));
    expect(flaser.length).toBe(truepos.length);
    expect(flaser.length).toBeLessThan(scans);
    // A stall repeats the laser pose (= odometry) of the line before while TRUEPOS moves on.
    const pose = (l: string): string => l.split(' ').slice(182, 185).join(' ');
    let frozen = 0;
    for (let i = 1; i < flaser.length; i++) if (pose(flaser[i]!) === pose(flaser[i - 1]!)) frozen++;
    expect(frozen).toBeGreaterThan(2);
    const b = rumbo('log', 'corrupt', '--in', join(dir, 'room.log'), '--out', join(dir, 'room-f2.log'), '--seed', '3', '--faults', 'stall,stream', '--stall-rate', '0.1', '--drop-rate', '0.05');
    expect(b.code).toBe(0);
    expect(readFileSync(join(dir, 'room-f2.log'), 'utf8')).toBe(text);
    const e = rumbo('eval', '--log', out, '--est', 'odometry');
    expect(e.code, e.stderr).toBe(0);
    expect(JSON.parse(e.stdout).poses).toBe(flaser.length);
  }, 60_000);

  it('log corrupt refuses an unknown profile and an impossible rate in one line', () => {
    const r = rumbo('log', 'corrupt', '--in', join(dir, 'room.log'), '--out', join(dir, 'z.log'), '--faults', 'real,gremlins');
    expect(r.code).toBe(2);
    expect(r.stderr.trim()).toBe("rumbo log: --faults: unknown profile 'gremlins' (have: none, stall, slip, turn, stream, kidnap, real)");
    const s = rumbo('log', 'corrupt', '--in', join(dir, 'room.log'), '--out', join(dir, 'z.log'), '--stall-rate', '2');
    expect(s.code).toBe(2);
    expect(s.stderr.trim()).toBe('rumbo log: fault options: --stall-rate: expected a probability in [0, 1], got 2');
    const t = rumbo('log', 'corrupt', '--in', join(dir, 'room.log'), '--out', join(dir, 'z.log'), '--stall-scans', '6-2');
    expect(t.code).toBe(2);
    expect(t.stderr).toMatch(/fault options: --stall-scans: expected whole numbers/);
  }, 60_000);
});
