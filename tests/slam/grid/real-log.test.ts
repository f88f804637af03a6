import { beforeAll, describe, expect, it } from 'vitest';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { gunzipSync } from 'fflate';
import { datasetPath, requireShared } from '../../../bench/lib/shared-data.js';
import type { OccupancyGrid } from '../../../src/core/types.js';
import { readCarmenFile } from '../../../src/io/carmen/node.js';
import { laserRecordToScan } from '../../../src/io/carmen/scan.js';
import { DEFAULT_MAP_THRESHOLDS } from '../../../src/io/map/map-server.js';
import { readMapServerFiles } from '../../../src/io/map/node.js';
import { GridSlam } from '../../../src/slam/grid/index.js';
import { main } from '../../../src/cli/main.js';
import { rumbo, type EvalScore } from './rumbo-cli.js';

/**
 * GridSlam on a real robot's log, the way a user runs it: `rumbo log corrupt` (the shared
 * logs' odometry is already corrected), `rumbo slam --engine grid`, `rumbo eval` for the
 * estimate and for the odometry. The first PREFIX scans of Freiburg 079 (360 beams) keep it to
 * a few seconds; they include revisits of the corridor.
 */
const PREFIX = 500;

let slam: EvalScore;
let odometry: EvalScore;
let dir = '';

beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'rumbo-real-log-'));
  const text = new TextDecoder().decode(gunzipSync(readFileSync(requireShared(datasetPath('freiburg-079-corrected.log.gz')))));
  const lines = text.split('\n');
  const keep: string[] = [];
  let scans = 0;
  for (const line of lines) {
    if (line.startsWith('FLASER ') && ++scans > PREFIX) break;
    keep.push(line);
  }
  writeFileSync(join(dir, 'prefix.log'), keep.join('\n') + '\n');
  rumbo('log', 'corrupt', '--in', join(dir, 'prefix.log'), '--out', join(dir, 'c.log'), '--seed', '1', '--quiet');
  // In this process (the command's own entry point), so a mutation test sees the engine it runs.
  expect(await main(['slam', '--engine', 'grid', '--log', join(dir, 'c.log'), '--out', join(dir, 'poses.tsv'), '--map', join(dir, 'map.yaml'), '--quiet'])).toBe(0);
  slam = JSON.parse(rumbo('eval', '--log', join(dir, 'c.log'), '--est', join(dir, 'poses.tsv'))) as EvalScore;
  odometry = JSON.parse(rumbo('eval', '--log', join(dir, 'c.log'), '--est', 'odometry')) as EvalScore;
}, 180_000);

describe(`rumbo slam --engine grid on the first ${PREFIX} scans of Freiburg 079, corrupted (seed 1)`, () => {
  it('scores every scan, with revisits to judge', () => {
    expect(slam.local.count).toBe(PREFIX - 1);
    expect(slam.revisit.count).toBeGreaterThan(1000);
  });
  // Measured (seed 1): SLAM local 5.1 mm / 0.139°, revisit 44.6 mm / 0.172°, ATE 0.056 m;
  // odometry local 4.2 mm / 0.261°, revisit 268 mm / 1.69°, ATE 0.356 m. The odometry prior
  // ten times weaker: local 9.8 mm; no prior: 20 mm.
  it('local error: a few millimetres, near the odometry\'s in translation and well under it in rotation', () => {
    expect(slam.local.trans.mean).toBeLessThan(0.0075);
    expect(slam.local.trans.mean).toBeLessThan(1.8 * odometry.local.trans.mean);
    expect(slam.local.rot.mean).toBeLessThan(0.16);
    expect(slam.local.rot.mean).toBeLessThan(0.7 * odometry.local.rot.mean);
  });
  it('revisit error: centimetres where the odometry is off by far more', () => {
    expect(slam.revisit.trans.mean).toBeLessThan(0.06);
    expect(slam.revisit.rot.mean).toBeLessThan(0.25);
    expect(slam.revisit.trans.mean).toBeLessThan(0.25 * odometry.revisit.trans.mean);
    expect(slam.ate.rmse).toBeLessThan(0.25 * odometry.ate.rmse);
  });
  it('the exported map (YAML + PGM) is the engine\'s final grid, cell by cell', async () => {
    // The same engine over the same log in this process: deterministic, so the same grid.
    const engine = new GridSlam();
    for await (const rec of readCarmenFile(join(dir, 'c.log'))) {
      if (rec.type !== 'FLASER' && rec.type !== 'ROBOTLASER1') continue;
      const { scan, odometry: o } = laserRecordToScan(rec);
      engine.update(scan, o);
    }
    // trajectory() runs the engine's final optimisation, which moves submaps: the CLI calls it
    // before it writes the map, so the exported map is the optimised one.
    engine.trajectory();
    const g: OccupancyGrid = engine.map.grid();
    const back = readMapServerFiles(join(dir, 'map.yaml'));
    expect([back.width, back.height]).toEqual([g.width, g.height]);
    expect(back.resolution).toBeCloseTo(g.resolution, 9);
    expect(back.originX).toBeCloseTo(g.originX, 6);
    expect(back.originY).toBeCloseTo(g.originY, 6);
    // Trinary: occupied at ≥ 65 %, free at ≤ 19.6 %, everything else unknown.
    const { occupiedThresh, freeThresh } = DEFAULT_MAP_THRESHOLDS;
    const want = Array.from(g.data, (v) => (v < 0 ? -1 : v >= occupiedThresh * 100 ? 100 : v <= freeThresh * 100 ? 0 : -1));
    let wrong = 0;
    for (let i = 0; i < want.length; i++) if (back.data[i] !== want[i]) wrong++;
    expect(wrong).toBe(0);
    // A real map: walls and free space, not a blank.
    expect(want.filter((v) => v === 100).length).toBeGreaterThan(1000);
    expect(want.filter((v) => v === 0).length).toBeGreaterThan(10000);
  }, 60_000);
});
