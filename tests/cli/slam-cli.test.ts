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
      expect(r.stderr.trim()).toMatch(new RegExp(`bad.log: line 3: FLASER: field 'range\\[2\\]': expected a number, got 'x'$`));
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
    expect(c.stderr.trim()).toBe("rumbo log: --trans: expected a number, got 'lots'");
  }, 60_000);
});
