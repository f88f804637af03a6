import { describe, expect, it } from 'vitest';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { getPreset } from '../../../src/scene/presets.js';
import { rasterizeWalls } from '../../../src/planner/rasterize.js';
import { mapServerToGrid, mapYaml, occupancyToPgm, parseMapYaml, parsePgm } from '../../../src/io/map/map-server.js';
import { sceneFromMap, traceOutline } from '../../../src/io/map/scene-from-map.js';
import { loadMapScene } from '../../../src/io/map/node.js';
import { World } from '../../../src/sim/world.js';
import { Rng } from '../../../src/core/rng.js';
import type { Pose2 } from '../../../src/core/pose.js';
import { rayAgreement } from './ray-agreement.js';
import { spawnSync } from 'node:child_process';
import { compose, inverse } from '../../../src/core/pose.js';
import { serializeScene } from '../../../src/io/scene/parse.js';
import { readCarmenFileEntries } from '../../../src/io/carmen/node.js';
import { collectLogTrajectories } from '../../../src/io/carmen/trajectory.js';

const root = join(import.meta.dirname, '..', '..', '..');
function rumbo(...args: string[]): { code: number; stdout: string; stderr: string } {
  const r = spawnSync(process.execPath, [join(root, 'bin', 'rumbo.js'), ...args], { cwd: root, encoding: 'utf8', timeout: 120_000 });
  return { code: r.status ?? -1, stdout: r.stdout, stderr: r.stderr };
}

const RES = 0.05;

function freePoses(world: World, bounds: { minX: number; minY: number; maxX: number; maxY: number }, n: number, seed: number, clear = 0.3): Pose2[] {
  const rng = new Rng(seed);
  const out: Pose2[] = [];
  while (out.length < n) {
    const x = rng.uniform(bounds.minX, bounds.maxX);
    const y = rng.uniform(bounds.minY, bounds.maxY);
    if (world.nearestWallDistance(x, y) > clear) out.push({ x, y, theta: rng.uniform(-Math.PI, Math.PI) });
  }
  return out;
}

describe('ROS map → scene', () => {
  it('traces occupied cells as merged runs, not one segment per cell edge', () => {
    // A wall 100 cells long and 3 thick, and a lone cell.
    const w = 120;
    const h = 10;
    const occ = new Uint8Array(w * h);
    for (let r = 2; r < 5; r++) for (let c = 5; c < 105; c++) occ[r * w + c] = 1;
    occ[8 * w + 110] = 1;
    const segs = traceOutline(occ, w, h);
    expect(segs).toHaveLength(8);
    expect(segs).toContainEqual([5, 2, 105, 2]);
    expect(segs).toContainEqual([105, 2, 105, 5]);
    expect(segs).toContainEqual([110, 8, 111, 8]);
  });

  it('a slanted wall comes back as a few slanted segments, still closed to rays from either side', () => {
    const wall: [number, number, number, number] = [0.2, 0.3, 4.1, 2.2];
    const grid = rasterizeWalls([wall], RES);
    const occ = Uint8Array.from(grid.data, (v) => (v === 100 ? 1 : 0));
    const exact = traceOutline(occ, grid.width, grid.height, 0);
    const simple = traceOutline(occ, grid.width, grid.height);
    expect(exact.length).toBeGreaterThan(60); // a staircase: two segments per step
    expect(simple.length).toBeLessThan(16);
    const toWorld = (s: number[]) => [grid.originX + s[0]! * RES, grid.originY + s[1]! * RES, grid.originX + s[2]! * RES, grid.originY + s[3]! * RES] as [number, number, number, number];
    const world = new World(simple.map(toWorld));
    // Rays across the wall from both sides, all along it, hit within a cell or two of the line.
    const nx = -(wall[3] - wall[1]);
    const ny = wall[2] - wall[0];
    const nl = Math.hypot(nx, ny);
    for (let t = 0.05; t <= 0.95; t += 0.01) {
      const px = wall[0] + t * (wall[2] - wall[0]);
      const py = wall[1] + t * (wall[3] - wall[1]);
      for (const side of [1, -1]) {
        const ox = px + (side * nx) / nl;
        const oy = py + (side * ny) / nl;
        const r = world.castRay(ox, oy, Math.atan2(-side * ny, -side * nx), 3);
        expect(r, `t=${t.toFixed(2)} side ${side}`).toBeGreaterThan(1 - 3 * RES);
        expect(r).toBeLessThan(1);
      }
    }
  });

  it("round trip: a preset rasterised to a map_server map and imported again casts the preset's rays within a cell", () => {
    const preset = getPreset('seed-floor')!;
    const grid = rasterizeWalls(preset.walls, RES);
    const meta = parseMapYaml(mapYaml(grid, 'seed-floor.pgm'));
    const back = mapServerToGrid(meta, parsePgm(occupancyToPgm(grid)));
    const { scene } = sceneFromMap(back, { start: preset.start, goal: preset.goal, yaw: meta.origin[2], meta });
    const original = new World(preset.walls);
    const imported = new World(scene.walls);
    const bounds = { minX: grid.originX, minY: grid.originY, maxX: grid.originX + grid.width * RES, maxY: grid.originY + grid.height * RES };
    const poses = freePoses(original, bounds, 200, 7);
    const a = rayAgreement(original, imported, poses, preset.lidar);
    // A wall line lies inside its cells: the outline is at most one cell (plus the corner
    // diagonal at grazing angles) in front of it.
    // Beams across a cell's diagonal or through a wall end's extra cell are the rest.
    expect(a.agree(RES * Math.SQRT2)).toBeGreaterThan(0.98);
    expect(a.quantile(0.5)).toBeLessThanOrEqual(RES + 1e-6);
    expect(a.quantile(0.95)).toBeLessThanOrEqual(RES * Math.SQRT2);
    expect(a.oneHit / a.beams).toBeLessThan(0.005);
  });

  it("round trip: the map 'rumbo slam --map' writes, imported again, casts the scene's rays within a cell", async () => {
    // A noise-free run, so what differs is the map's own rasterisation and SLAM, not the sensor.
    const dir = mkdtempSync(join(tmpdir(), 'rumbo-maprt-'));
    const preset = getPreset('seed-floor')!;
    const quiet = { ...preset, noise: { lidar: { ...preset.noise.lidar, model: 'none' as const }, odometry: { ...preset.noise.odometry, model: 'none' as const } } };
    writeFileSync(join(dir, 's.json'), serializeScene(quiet));
    const sim = rumbo('sim', '--scene', join(dir, 's.json'), '--slam', 'oracle', '--log', join(dir, 'run.clf'), '--out', join(dir, 'r.json'), '--quiet');
    expect(sim.code, sim.stderr).toBe(0);
    const slam = rumbo('slam', '--engine', 'grid', '--log', join(dir, 'run.clf'), '--map', join(dir, 'm.yaml'), '--out', join(dir, 'p.tsv'), '--quiet');
    expect(slam.code, slam.stderr).toBe(0);
    const traj = await collectLogTrajectories(readCarmenFileEntries(join(dir, 'run.clf')));
    // The map frame is the start pose's: compare in it.
    const mapFromWorld = inverse(preset.start);
    const truth = traj.truth!.map((p) => compose(mapFromWorld, p));
    const { scene } = loadMapScene(join(dir, 'm.yaml'), { start: truth[0]!, goal: truth[truth.length - 1]! });
    const original = new World(
      preset.walls.map(([x1, y1, x2, y2]) => {
        const a = compose(mapFromWorld, { x: x1, y: y1, theta: 0 });
        const b = compose(mapFromWorld, { x: x2, y: y2, theta: 0 });
        return [a.x, a.y, b.x, b.y] as [number, number, number, number];
      }),
    );
    const imported = new World(scene.walls);
    // From where the robot was: every wall in range of those poses was seen from there.
    const poses = truth.filter((_, i) => i % 4 === 0);
    const a = rayAgreement(original, imported, poses, preset.lidar);
    // Half the beams land within a cell across the wall. GridSlam's walls are 2–3 cells thick
    // (its hit footprint spreads each return over the neighbouring cells, with sensor noise or
    // not), so the outline the import traces sits up to 2–3 cells in front of the true line.
    expect(a.quantile(0.5)).toBeLessThanOrEqual(RES + 1e-6);
    expect(a.agree(RES * Math.SQRT2)).toBeGreaterThan(0.6);
    expect(a.agree(3 * RES)).toBeGreaterThan(0.95);
    expect(a.oneHit / a.beams).toBeLessThan(0.01);
  });

  it('rotates the map by the origin yaw about its lower-left corner', () => {
    // One occupied cell at column 2, row 0 (bottom row), 0.5 m cells, origin (1, 2) turned 90°.
    const grid = { resolution: 0.5, originX: 1, originY: 2, width: 4, height: 1, data: Int8Array.from([0, 0, 100, 0]) };
    const { scene } = sceneFromMap(grid, { yaw: Math.PI / 2, start: { x: 0.75, y: 2.25, theta: 0 }, goal: { x: 0.75, y: 3.75 } });
    // Grid x runs along world +y now: the cell spans world x ∈ [0.5, 1], y ∈ [3, 3.5].
    const xs = scene.walls.flatMap((w) => [w[0], w[2]]);
    const ys = scene.walls.flatMap((w) => [w[1], w[3]]);
    expect(Math.min(...xs)).toBeCloseTo(0.5, 9);
    expect(Math.max(...xs)).toBeCloseTo(1, 9);
    expect(Math.min(...ys)).toBeCloseTo(3, 9);
    expect(Math.max(...ys)).toBeCloseTo(3.5, 9);
  });

  it('picks a start and a reachable goal in free space when none is given, and refuses bad ones', () => {
    const preset = getPreset('seed-floor')!;
    const grid = rasterizeWalls(preset.walls, RES);
    const m = sceneFromMap(grid, {});
    expect(m.picked).toEqual({ start: true, goal: true });
    const world = new World(m.scene.walls);
    expect(world.nearestWallDistance(m.scene.start.x, m.scene.start.y)).toBeGreaterThan(preset.robot.bodyRadius + 0.1);
    expect(world.nearestWallDistance(m.scene.goal.x, m.scene.goal.y)).toBeGreaterThan(preset.robot.bodyRadius + 0.1);
    expect(Math.hypot(m.scene.goal.x - m.scene.start.x, m.scene.goal.y - m.scene.start.y)).toBeGreaterThan(2);
    expect(() => sceneFromMap(grid, { start: { x: 0, y: 0, theta: 0 } }, 'f.yaml')).toThrow(/^f\.yaml: --start \(0, 0\) is on an occupied cell/);
    expect(() => sceneFromMap(grid, { goal: { x: 50, y: 0 } }, 'f.yaml')).toThrow(/--goal \(50, 0\) is outside the map/);
    expect(() => sceneFromMap(grid, { goal: { x: 0.1, y: 0.75 } }, 'f.yaml')).toThrow(/less than the robot's 0.15 m radius/);
    const solid = { ...grid, data: new Int8Array(grid.data.length).fill(100) };
    expect(() => sceneFromMap(solid, {}, 'f.yaml')).toThrow(/no free cell/);
  });

  it('a hand-written map_server YAML using every optional field imports and simulates', () => {
    const dir = mkdtempSync(join(tmpdir(), 'rumbo-handmap-'));
    // 8 × 6 m room at 0.1 m, walls 2 cells thick, drawn negated (occupied = white) in scale mode, 16-bit ASCII.
    const w = 80;
    const h = 60;
    const px: number[] = [];
    for (let r = 0; r < h; r++)
      for (let c = 0; c < w; c++) {
        const wall = r < 2 || r >= h - 2 || c < 2 || c >= w - 2 || (c >= 38 && c < 40 && r > 15);
        const unknown = c >= 70 && r >= 50 && !wall;
        px.push(wall ? 65535 : unknown ? 20000 : 0);
      }
    const rows: string[] = [];
    for (let r = 0; r < h; r++) rows.push(px.slice(r * w, (r + 1) * w).join(' '));
    writeFileSync(join(dir, 'my room #2.pgm'), `P2\n# hand-made\n${w} ${h}\n65535\n${rows.join('\n')}\n`);
    writeFileSync(
      join(dir, 'room.yaml'),
      [
        '# my floor, drawn by hand',
        'image: "my room #2.pgm"   # a name with a space and a hash',
        'mode: "scale"',
        'resolution: 0.1',
        'origin:',
        '  - -1.0',
        '  - 2.0',
        '  - 0.3   # yaw [rad]',
        'negate: 1',
        "occupied_thresh: 0.7",
        'free_thresh: 0.2',
        '',
      ].join('\n'),
    );
    const m = loadMapScene(join(dir, 'room.yaml'));
    expect(m.meta).toMatchObject({ image: 'my room #2.pgm', mode: 'scale', negate: 1, occupiedThresh: 0.7, freeThresh: 0.2, origin: [-1, 2, 0.3] });
    expect(m.counts.occupied).toBeGreaterThan(500);
    expect(m.counts.unknown).toBeGreaterThan(50);
    // The rotated room: its lower-left corner is the origin.
    const xs = m.scene.walls.flatMap((x) => [x[0], x[2]]);
    expect(Math.min(...xs)).toBeCloseTo(-1 - 6 * Math.sin(0.3), 6);
    const r = rumbo('sim', '--scene', join(dir, 'room.yaml'), '--slam', 'oracle', '--max-seconds', '120', '--quiet');
    expect(r.code, r.stderr).toBe(0);
    const res = JSON.parse(r.stdout) as { outcome: string; collisions: number; scene: string };
    expect(res).toMatchObject({ outcome: 'reached', collisions: 0 });
    // Given flags win, and a start in a wall is one line naming the file.
    const bad = rumbo('sim', '--scene', join(dir, 'room.yaml'), '--start', '-1,2,0');
    expect(bad.code).toBe(2);
    expect(bad.stderr.trim().split('\n')).toHaveLength(1);
    expect(bad.stderr).toMatch(/room\.yaml: --start \(-1, 2\) is on an occupied cell/);
  });
});
