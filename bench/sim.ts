/**
 * `rumbo bench sim [--seconds T] [--scans N]`: simulator figures.
 * - Ray casting: full 360-beam LDS scans per second (ideal ranges, World.castScan) from
 *   random free poses on seed-floor and on generated room grids of 40 and 2,000 walls
 *   (same wall density), to show the cost does not grow with the number of walls.
 * - The same on two scenes imported from ROS maps (rasterised at 5 cm, traced back into
 *   walls): the import must keep this speed.
 * - Real time factor: an open-loop run (Simulator: 100 Hz physics, 360 beams at 5 Hz,
 *   realistic LDS and motion odometry noise) on the 2,000-wall scene.
 * Prints figures; never passes or fails.
 */
import { parseArgs } from 'node:util';
import { CliError } from '../src/cli/errors.js';
import { getPreset } from '../src/scene/presets.js';
import type { Scene } from '../src/scene/types.js';
import { box, sceneBounds } from '../src/scene/walls.js';
import { World } from '../src/sim/world.js';
import { Simulator } from '../src/sim/simulator.js';
import { generateRoomGrid } from '../src/scene/generate.js';
import { Rng } from '../src/core/rng.js';
import { rasterizeWalls } from '../src/planner/rasterize.js';
import { sceneFromMap } from '../src/io/map/scene-from-map.js';
import type { Pose2 } from '../src/core/pose.js';

/** Timed repetitions per figure; the best is reported. */
const REPEATS = 3;

/** A 20 m square room with 60 slanted walls 1–4 m long: what staircases cost an imported map. */
function slantedWalls(): Scene {
  const rng = new Rng(3);
  const walls: [number, number, number, number][] = box(0, 0, 20, 20);
  const clamp = (v: number): number => Math.min(19.9, Math.max(0.1, v));
  for (let i = 0; i < 60; i++) {
    const x = rng.uniform(1, 19);
    const y = rng.uniform(1, 19);
    const a = rng.uniform(0, Math.PI);
    const l = rng.uniform(1, 4);
    walls.push([x, y, clamp(x + l * Math.cos(a)), clamp(y + l * Math.sin(a))]);
  }
  const base = getPreset('seed-floor')!;
  return { ...base, name: 'slanted walls', walls, start: { x: 0.5, y: 0.5, theta: 0 }, goal: { x: 19.5, y: 19.5 } };
}

/** The scene as a ROS map would bring it in: rasterised at 5 cm, then traced back into walls. */
function asRosMap(scene: Scene): Scene {
  const grid = rasterizeWalls(scene.walls, 0.05);
  return sceneFromMap(grid, { start: scene.start, goal: scene.goal }).scene;
}

function freePoses(scene: Scene, world: World, n: number, seed: number): Pose2[] {
  const rng = new Rng(seed);
  const { minX, minY, maxX, maxY } = sceneBounds(scene);
  const out: Pose2[] = [];
  while (out.length < n) {
    const x = rng.uniform(minX, maxX);
    const y = rng.uniform(minY, maxY);
    if (world.nearestWallDistance(x, y) > scene.robot.bodyRadius) out.push({ x, y, theta: rng.uniform(-Math.PI, Math.PI) });
  }
  return out;
}

interface CastFigure {
  name: string;
  walls: number;
  cellSize: number;
  scansPerSecond: number;
  /** Per second of this process's CPU time: less disturbed by other processes on the machine. */
  scansPerCpuSecond: number;
  usPerBeam: number;
  hitFraction: number;
}

function benchCasting(name: string, scene: Scene, scans: number): CastFigure {
  const world = new World(scene.walls);
  const poses = freePoses(scene, world, 500, 99);
  const out = new Float32Array(scene.lidar.beams);
  // Warm up the JIT, then time.
  for (let i = 0; i < 200; i++) world.castScan(poses[i % poses.length]!, scene.lidar, out);
  let hits = 0;
  // Best of REPEATS: the machine is shared, the fastest run is the least disturbed one.
  let s = Infinity;
  let cpu = Infinity;
  for (let rep = 0; rep < REPEATS; rep++) {
    hits = 0;
    const t0 = performance.now();
    const c0 = process.cpuUsage();
    for (let i = 0; i < scans; i++) {
      world.castScan(poses[i % poses.length]!, scene.lidar, out);
      if (i % 50 === 0) for (let k = 0; k < out.length; k++) if (out[k]! < Infinity) hits++;
    }
    const c = process.cpuUsage(c0);
    s = Math.min(s, (performance.now() - t0) / 1000);
    cpu = Math.min(cpu, (c.user + c.system) / 1e6);
  }
  return {
    name,
    walls: scene.walls.length,
    cellSize: world.cellSize,
    scansPerSecond: scans / s,
    scansPerCpuSecond: scans / cpu,
    usPerBeam: (s * 1e6) / (scans * scene.lidar.beams),
    hitFraction: hits / (Math.ceil(scans / 50) * out.length),
  };
}

interface RealTime {
  simSeconds: number;
  wallSeconds: number;
  cpuSeconds: number;
  factor: number;
  cpuFactor: number;
  scans: number;
  collisions: number;
  pathM: number;
}

function benchRealTime(scene: Scene, seconds: number): RealTime {
  const sim = new Simulator(scene, { seed: 5 });
  const rng = new Rng(17);
  const ticksPerRev = Math.round(1 / (sim.lidar.rateHz * sim.dt));
  const buf = new Float32Array(sim.lidar.beams);
  let scans = 0;
  let checksum = 0;
  const t0 = performance.now();
  const c0 = process.cpuUsage();
  const total = Math.round(seconds / sim.dt);
  for (let tick = 0; tick < total; tick++) {
    // A new random wheel command every 2 s; back off and turn after bumping into something.
    if (tick % 200 === 0) {
      if (sim.inContact) sim.setWheels({ left: -0.2, right: -0.1 });
      else sim.setWheels({ left: rng.uniform(0.05, 0.3), right: rng.uniform(0.05, 0.3) });
    }
    sim.step();
    if ((tick + 1) % ticksPerRev === 0) {
      const scan = sim.scan(buf);
      checksum += scan.ranges[0]! || 0;
      scans++;
    }
  }
  const wall = (performance.now() - t0) / 1000;
  const c = process.cpuUsage(c0);
  const cpu = (c.user + c.system) / 1e6;
  if (checksum === 12345.678) process.stdout.write(''); // keep the scan results alive
  return { simSeconds: sim.time, wallSeconds: wall, cpuSeconds: cpu, factor: sim.time / wall, cpuFactor: sim.time / cpu, scans, collisions: sim.collisions, pathM: sim.pathLength };
}

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({ args, options: { seconds: { type: 'string' }, scans: { type: 'string' }, help: { type: 'boolean' } }, strict: true });
  if (values.help) {
    process.stdout.write('usage: rumbo bench sim [--scans N (per repetition, default 4000)] [--seconds T (simulated, default 600)]\n');
    return;
  }
  const seconds = Number(values.seconds ?? 600);
  const scans = Number(values.scans ?? 4000);
  if (!(seconds > 0) || !(scans > 0)) throw new CliError('--seconds and --scans must be positive numbers');
  const big = generateRoomGrid({ seed: 1, walls: 2000 });
  const small = generateRoomGrid({ seed: 1, walls: 40 });
  const rows = [
    benchCasting('seed-floor', getPreset('seed-floor')!, scans),
    benchCasting('office', getPreset('office')!, scans),
    benchCasting('generated 40 walls', small, scans),
    benchCasting('generated 2000 walls', big, scans),
    benchCasting('office as ROS map', asRosMap(getPreset('office')!), scans),
    benchCasting('2000 walls as ROS map', asRosMap(big), scans),
    benchCasting('60 slanted walls', slantedWalls(), scans),
    benchCasting('slanted as ROS map', asRosMap(slantedWalls()), scans),
  ];
  const out: string[] = [];
  out.push(`rumbo bench sim: ray casting, 360-beam scans (rangeMax 6 m), uniform grid + DDA, best of ${REPEATS} × ${scans} scans`);
  out.push('');
  out.push(`${'scene'.padEnd(22)} ${'walls'.padStart(6)} ${'cell m'.padStart(7)} ${'scans/s'.padStart(9)} ${'scans/cpu-s'.padStart(12)} ${'µs/beam'.padStart(8)} ${'hits'.padStart(5)}`);
  for (const r of rows) {
    out.push(
      `${r.name.padEnd(22)} ${String(r.walls).padStart(6)} ${r.cellSize.toFixed(2).padStart(7)} ${r.scansPerSecond.toFixed(0).padStart(9)} ${r.scansPerCpuSecond.toFixed(0).padStart(12)} ${r.usPerBeam.toFixed(3).padStart(8)} ${(r.hitFraction * 100).toFixed(0).padStart(4)}%`,
    );
  }
  const ratio = rows[2]!.scansPerSecond / rows[3]!.scansPerSecond;
  const cpuRatio = rows[2]!.scansPerCpuSecond / rows[3]!.scansPerCpuSecond;
  out.push('');
  out.push(`cost ratio 2000 walls / 40 walls: ${ratio.toFixed(2)}× wall clock, ${cpuRatio.toFixed(2)}× CPU time (target: within 3×)`);
  process.stdout.write(out.join('\n') + '\n\n');

  let rt = benchRealTime(big, seconds);
  for (let rep = 1; rep < REPEATS; rep++) {
    const again = benchRealTime(big, seconds);
    if (again.wallSeconds < rt.wallSeconds) rt = again;
  }
  const lines = [
    `open loop on the 2000-wall scene: 100 Hz physics, 360 beams at 5 Hz, realistic LDS + motion odometry noise`,
    `  simulated ${rt.simSeconds.toFixed(0)} s in ${rt.wallSeconds.toFixed(3)} s wall (best of ${REPEATS}): ${rt.factor.toFixed(0)}× real time (target ≥ 1000×)`,
    `  CPU time ${rt.cpuSeconds.toFixed(3)} s: ${rt.cpuFactor.toFixed(0)}× real time per CPU second`,
    `  ${rt.scans} scans, ${rt.collisions} contact events, ${rt.pathM.toFixed(1)} m driven`,
  ];
  process.stdout.write(lines.join('\n') + '\n');
}
