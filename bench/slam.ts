/**
 * `rumbo bench slam [--seconds 300] [--seed 1] [--fr079 N]`
 *
 * Time per scan of each SeedSlam stage (clustering, fit = IEPF + merge + TLS refit,
 * correction = association of points to the map + Newton–Raphson, association = map
 * extension) and of the whole update, median and p95, on 360-beam scans:
 *   - the seed-floor tour in simulation (360° LDS, 360 beams), SeedSlam in the loop
 *     driving GridPlanner through the rooms;
 *   - the first N scans of Freiburg 079 (360 beams over 180°), when the dataset is there.
 * Target: SeedSlam ≤ 1 ms median per scan. Figures only; nothing passes or fails.
 */
import { existsSync } from 'node:fs';
import { parseArgs } from 'node:util';
import type { SlamEngine, SlamUpdate } from '../src/core/contracts.js';
import type { Point2, Pose2 } from '../src/core/pose.js';
import type { Odometry, Scan } from '../src/core/types.js';
import { readCarmenFileEntries } from '../src/io/carmen/node.js';
import { laserRecordToScan } from '../src/io/carmen/scan.js';
import { getPreset } from '../src/scene/presets.js';
import { Pilot, worldToMap } from '../src/pilot/pilot.js';
import { createPlanner } from '../src/planner/index.js';
import { SimRobot } from '../src/sim/sim-robot.js';
import { SeedSlam, type SeedSlamInfo } from '../src/slam/seed/index.js';
import { datasetPath } from './lib/shared-data.js';


/** Records the info of every update of the engine it wraps. */
class Timed implements SlamEngine {
  readonly name: string;
  readonly infos: SeedSlamInfo[] = [];
  constructor(readonly inner: SeedSlam) {
    this.name = inner.name;
  }
  get map() {
    return this.inner.map;
  }
  update(scan: Scan, odometry: Odometry): SlamUpdate {
    const u = this.inner.update(scan, odometry);
    this.infos.push(u.info as SeedSlamInfo);
    return u;
  }
  pose(): Pose2 {
    return this.inner.pose();
  }
  trajectory(): Pose2[] {
    return this.inner.trajectory();
  }
}

function quantile(xs: number[], q: number): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(q * s.length))] ?? NaN;
}

function report(title: string, infos: SeedSlamInfo[]): string {
  const stages: [string, (i: SeedSlamInfo) => number][] = [
    ['clustering', (i) => i.timings.clusteringMs],
    ['fit (IEPF+merge+TLS)', (i) => i.timings.fitMs],
    ['correction', (i) => i.timings.correctionMs],
    ['  of which index', (i) => i.timings.indexMs],
    ['association (map)', (i) => i.timings.associationMs],
    ['total update()', (i) => i.elapsedMs],
  ];
  const lines = [`${title}: ${infos.length} scans, map ${infos[infos.length - 1]?.mapSegments ?? 0} segments, corrected ${infos.filter((i) => i.corrected).length}`];
  lines.push(`  ${'stage'.padEnd(22)} ${'median ms'.padStart(10)} ${'p95 ms'.padStart(10)}`);
  for (const [name, f] of stages) {
    const xs = infos.map(f);
    lines.push(`  ${name.padEnd(22)} ${quantile(xs, 0.5).toFixed(3).padStart(10)} ${quantile(xs, 0.95).toFixed(3).padStart(10)}`);
  }
  const med = quantile(infos.map((i) => i.elapsedMs), 0.5);
  lines.push(`  SeedSlam median ${med.toFixed(3)} ms per scan (target ≤ 1 ms): ${med <= 1 ? 'met' : 'NOT met'}`);
  return lines.join('\n');
}

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({
    args,
    options: {
      seconds: { type: 'string', default: '300' },
      seed: { type: 'string', default: '1' },
      fr079: { type: 'string', default: '2000' },
    },
    strict: true,
  });
  const scene = getPreset('seed-floor')!;
  const tour: Point2[] = [...(scene.rooms ?? []).map((r) => ({ x: r.x, y: r.y })), { x: scene.start.x, y: scene.start.y }];
  const slam = new Timed(new SeedSlam());
  const robot = new SimRobot(scene, { seed: Number(values.seed) });
  const pilot = new Pilot({ robot, slam, planner: createPlanner('grid', scene.robot), goal: worldToMap(scene.start, tour[0]!), worldFromMap: scene.start, stopOnCollision: false });
  let k = 0;
  let last = -1;
  for (;;) {
    const f = await pilot.step();
    if (f.outcome && f.step !== last) {
      last = f.step;
      k = (k + 1) % tour.length;
      pilot.setGoal(worldToMap(scene.start, tour[k]!));
    }
    if (f.time >= Number(values.seconds)) break;
  }
  await robot.close();
  const beams = slam.infos.length ? (slam.infos[0]!.features.points.length / 2) : 0;
  process.stdout.write(report(`seed-floor tour in simulation (${Number(values.seconds)} s, 360-beam LDS, ~${beams} valid points in the first scan)`, slam.infos.slice(1)) + '\n');

  const fr = datasetPath('freiburg-079-corrected.log.gz');
  const n = Number(values.fr079);
  if (n > 0 && existsSync(fr)) {
    const s = new SeedSlam();
    const infos: SeedSlamInfo[] = [];
    for await (const { record } of readCarmenFileEntries(fr)) {
      if (record.type !== 'FLASER') continue;
      const { scan, odometry } = laserRecordToScan(record);
      infos.push(s.update(scan, odometry).info as SeedSlamInfo);
      if (infos.length >= n) break;
    }
    process.stdout.write(report(`Freiburg 079, first ${infos.length} scans (360 beams over 180°)`, infos.slice(1)) + '\n');
  }
}
