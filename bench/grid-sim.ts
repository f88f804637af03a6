/**
 * `rumbo bench grid-sim`: GridSlam in simulation.
 *  1. The seed-floor and office tours (closed loop: `rumbo sim --slam grid`, `motion` odometry
 *     noise from the presets), with swept LDS scans (the presets' realistic noise) and
 *     instantaneous ones: ATE of the SLAM pose vs odometry.
 *  2. A drive once around a ring corridor (≈ 40 m) with 3× the default `motion` noise, mapped
 *     without loop closure and with it; both maps written as ROS map_server PGM + YAML under
 *     --out-dir (default /tmp/rumbo-grid-bench) so the closure can be seen.
 * Prints figures; never passes or fails.
 */
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { DEFAULT_ODOMETRY_NOISE } from '../src/core/params.js';
import type { Pose2 } from '../src/core/pose.js';
import type { Odometry, Scan } from '../src/core/types.js';
import { absoluteTrajectoryError } from '../src/eval/index.js';
import { writeMapServerFiles } from '../src/io/map/node.js';
import { makeScene } from '../src/scene/defaults.js';
import type { Scene, Wall } from '../src/scene/types.js';
import { box } from '../src/scene/walls.js';
import { SimRobot } from '../src/sim/sim-robot.js';
import { GridSlam } from '../src/slam/grid/index.js';
import { DeskewingSlam } from '../src/slam/deskewing.js';

/** A ring corridor 2 m wide around a 10 m × 6 m block, with niches and pillars so it is not featureless. */
function ringScene(): Scene {
  const walls: Wall[] = [...box(-1, -1, 13, 9), ...box(1, 1, 11, 7)];
  for (const [x, y] of [[3, -1], [7, 9], [13, 4], [-1, 3]] as const) walls.push(...box(x - 0.15, y - 0.15, x + 0.15, y + 0.15));
  walls.push([4, 1, 4, 0.4], [8, 7, 8, 7.6], [11, 3, 11.5, 3], [1, 5, 0.5, 5], [5.5, -1, 5.5, -0.5], [2, 9, 2, 8.6]);
  const noise = {
    odometry: { ...DEFAULT_ODOMETRY_NOISE, alpha1: 0.06, alpha2: 0.03, alpha3: 0.03, alpha4: 0.015, radiusBias: 0.015, baseBias: 0.03 },
  };
  return makeScene({ name: 'Ring corridor', walls, start: { x: 0, y: 0, theta: 0 }, goal: { x: 0, y: 1 }, seed: 3, noise });
}

interface Recorded {
  scans: Scan[];
  odometry: Odometry[];
  truth: Pose2[];
}

/** Drives the waypoints with a simple heading controller on the true pose (the tour is scripted). */
function driveRing(): Recorded {
  const robot = new SimRobot(ringScene());
  const wps = [
    { x: 12, y: 0 },
    { x: 12, y: 8 },
    { x: 0, y: 8 },
    { x: 0, y: 0 },
    { x: 6, y: 0 },
  ];
  const out: Recorded = { scans: [], odometry: [], truth: [] };
  let w = 0;
  for (let k = 0; k < 5000 && w < wps.length; k++) {
    const s = robot.nextSync();
    if (s.kind !== 'scan') break;
    out.scans.push(s.scan);
    out.odometry.push(s.odometry);
    out.truth.push(s.truth!.pose);
    const p = s.truth!.pose;
    const t = wps[w]!;
    if (Math.hypot(t.x - p.x, t.y - p.y) < 0.3) {
      w++;
      continue;
    }
    const err = Math.atan2(Math.sin(Math.atan2(t.y - p.y, t.x - p.x) - p.theta), Math.cos(Math.atan2(t.y - p.y, t.x - p.x) - p.theta));
    const v = Math.abs(err) > 0.6 ? 0.02 : 0.25;
    const om = Math.max(-1.5, Math.min(1.5, 2.5 * err));
    const b = robot.params.wheelBase;
    robot.drive({ left: v - (om * b) / 2, right: v + (om * b) / 2 });
  }
  robot.stop();
  return out;
}

export { driveRing };

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({ args, options: { 'out-dir': { type: 'string', default: '/tmp/rumbo-grid-bench' }, 'ring-params': { type: 'string', default: '{}' } }, strict: true });
  const outDir = values['out-dir']!;
  mkdirSync(outDir, { recursive: true });
  const cli = join(dirname(fileURLToPath(import.meta.url)), '..', 'bin', 'rumbo.js');

  process.stdout.write('GridSlam in simulation (closed loop, rumbo sim --slam grid, motion odometry noise)\n');
  process.stdout.write('| scene | LDS scans | outcome | path [m] | ATE GridSlam [m] | ATE odometry [m] | SLAM ms/scan |\n|---|---|---|---|---|---|---|\n');
  for (const scene of ['seed-floor', 'office']) {
    // The presets' realistic LDS sweeps its scans (motion distortion, deskewed by SLAM); the thesis's did not.
    for (const [lds, flag] of [['swept', '--motion-distortion'], ['instantaneous', '--no-motion-distortion']] as const) {
      const res = join(outDir, `sim-${scene}-grid-${lds}.json`);
      execFileSync(process.execPath, [cli, 'sim', '--scene', scene, '--slam', 'grid', flag, '--out', res], { stdio: ['ignore', 'ignore', 'inherit'] });
      const r = JSON.parse(readFileSync(res, 'utf8')) as Record<string, number | string>;
      process.stdout.write(
        `| ${scene} | ${lds} | ${r.outcome} | ${Number(r.pathLengthM).toFixed(1)} | ${Number(r.ateRmseM).toFixed(4)} | ${Number(r.odometryAteRmseM).toFixed(4)} | ${Number(r.slamMsMean).toFixed(1)} |\n`,
      );
    }
  }

  const rec = driveRing();
  let len = 0;
  for (let i = 1; i < rec.truth.length; i++) len += Math.hypot(rec.truth[i]!.x - rec.truth[i - 1]!.x, rec.truth[i]!.y - rec.truth[i - 1]!.y);
  process.stdout.write(`\nRing corridor: ${rec.scans.length} scans, ${len.toFixed(1)} m driven once around, 3× default motion noise\n`);
  const odoAte = absoluteTrajectoryError(rec.odometry.map((o) => o.pose), rec.truth);
  process.stdout.write(`odometry ATE ${odoAte.rmse.toFixed(3)} m\n`);
  for (const [label, options] of [
    ['before (no loop closure)', { closureEveryNodes: 1e9, closureEveryMetres: 1e9 }],
    ['after (loop closure)', {}],
  ] as const) {
    // --ring-params '{...}': GridSlam options for the ring only (the tours use rumbo sim's defaults).
    // Deskewed as createSlam('grid') does (the ring's realistic LDS sweeps its scans).
    const grid = new GridSlam({ ...(JSON.parse(values['ring-params']!) as Record<string, unknown>), ...options });
    const slam = new DeskewingSlam(grid);
    let closures = 0;
    for (let i = 0; i < rec.scans.length; i++) closures = slam.update(rec.scans[i]!, rec.odometry[i]!).info.loopClosures as number;
    const ate = absoluteTrajectoryError(slam.trajectory(), rec.truth);
    const file = join(outDir, `ring-${label.startsWith('before') ? 'before' : 'after'}.yaml`);
    const pgm = writeMapServerFiles(file, slam.map.grid());
    process.stdout.write(`${label}: ATE ${ate.rmse.toFixed(3)} m (max ${ate.max.toFixed(3)} m), loop closures ${closures}, map → ${file}, ${pgm}\n`);
    process.stdout.write(`  closure candidates: ${JSON.stringify(grid.closureStats)}\n`);
  }
}
