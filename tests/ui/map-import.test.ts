import { describe, expect, it } from 'vitest';
import { mapYaml, MAX_MAP_YAML_BYTES, MAX_PGM_BYTES, occupancyToPgm } from '../../src/io/map/map-server.js';
import type { OccupancyGrid } from '../../src/core/types.js';
import { importMapFiles } from '../../src/ui/shell/map-import.js';
import { formatBytes, readBytesFile, readTextFile, tooLarge, type GivenFile } from '../../src/ui/shell/file-read.js';
import { DEFAULT_ROBOT } from '../../src/core/params.js';

/** A file as the page gets it; `reads` counts the reads, so a test can tell a refused file was never read. */
function file(name: string, data: string | Uint8Array, size?: number): GivenFile & { reads: number } {
  const bytes = typeof data === 'string' ? new TextEncoder().encode(data) : data;
  const f = {
    name,
    size: size ?? bytes.length,
    reads: 0,
    text: async () => (f.reads++, new TextDecoder().decode(bytes)),
    arrayBuffer: async () => (f.reads++, bytes.slice().buffer),
  };
  return f;
}

/** A 6 m × 4 m room at 5 cm (walls 2 cells thick), free inside, unknown outside: what rumbo's own map export looks like. */
function roomGrid(): OccupancyGrid {
  const res = 0.05;
  const w = 140;
  const h = 100;
  const data = new Int8Array(w * h).fill(-1);
  const x0 = 10;
  const y0 = 10;
  const x1 = x0 + 120;
  const y1 = y0 + 80;
  for (let r = y0; r < y1; r++) {
    for (let c = x0; c < x1; c++) {
      const edge = r < y0 + 2 || r >= y1 - 2 || c < x0 + 2 || c >= x1 - 2;
      data[r * w + c] = edge ? 100 : 0;
    }
  }
  return { resolution: res, originX: -1.5, originY: -0.5, width: w, height: h, data };
}

/** The cell value of the grid at a world point (no yaw). */
function cellAt(g: OccupancyGrid, x: number, y: number): number {
  return g.data[Math.floor((y - g.originY) / g.resolution) * g.width + Math.floor((x - g.originX) / g.resolution)]!;
}

describe('ROS map import in the app', () => {
  it('imports rumbo\'s own map export (YAML + PGM, in either order): walls around the room, start and goal in its free space', async () => {
    const g = roomGrid();
    for (const order of [0, 1]) {
      const files = [file('map.yaml', mapYaml(g, 'map.pgm')), file('map.pgm', occupancyToPgm(g))];
      const r = await importMapFiles(order ? files.reverse() : files);
      expect(r.ok).toBe(true);
      if (!r.ok) return;
      expect(r.message).toMatch(/^Loaded map\.yaml \+ map\.pgm: 140×100 cells → \d+ walls; start and goal picked in free space/);
      expect(r.scene.name).toBe('map');
      // The room's inner and outer outline: 8 straight walls.
      expect(r.scene.walls).toHaveLength(8);
      const xs = r.scene.walls.flatMap((w) => [w[0], w[2]]);
      expect(Math.min(...xs)).toBeCloseTo(-1.5 + 10 * 0.05, 9);
      expect(Math.max(...xs)).toBeCloseTo(-1.5 + 130 * 0.05, 9);
      for (const p of [r.scene.start, r.scene.goal]) {
        expect(cellAt(g, p.x, p.y)).toBe(0);
        // With room for the robot: at least its radius from the walls' inner faces.
        expect(p.x - (-1.5 + 12 * 0.05)).toBeGreaterThanOrEqual(DEFAULT_ROBOT.bodyRadius);
        expect(-1.5 + 128 * 0.05 - p.x).toBeGreaterThanOrEqual(DEFAULT_ROBOT.bodyRadius);
      }
      expect(Math.hypot(r.scene.goal.x - r.scene.start.x, r.scene.goal.y - r.scene.start.y)).toBeGreaterThan(1);
    }
  });

  it('reads a hand-written map_server YAML with every optional field: scale mode, negate, thresholds, a yawed block-list origin, a quoted name with #', async () => {
    // 40 × 30 cells at 10 cm: a closed room, drawn negated (occupied = white) in ASCII PGM.
    const w = 40;
    const h = 30;
    const rows: string[] = [];
    for (let r = 0; r < h; r++) {
      const row: number[] = [];
      for (let c = 0; c < w; c++) {
        const wall = r < 2 || r >= h - 2 || c < 2 || c >= w - 2;
        // negate: 1 → occupied pixels are bright. 200/255 = p 0.78 > 0.7 occupied; 20/255 = 0.08 < 0.25 free.
        row.push(wall ? 200 : 20);
      }
      rows.push(row.join(' '));
    }
    const pgm = `P2\n# drawn by hand\n${w} ${h}\n255\n${rows.join('\n')}\n`;
    const yaml = [
      '# my lab, drawn in GIMP',
      'image: "lab #2.pgm"   # the image beside this file',
      'mode: "scale"',
      'resolution: 0.1',
      'origin:',
      '  - 1.0',
      '  - 2.0',
      `  - ${Math.PI / 2}`,
      'negate: 1',
      'occupied_thresh: 0.7',
      'free_thresh: 0.25',
      'unknown_key: kept out of it',
      '',
    ].join('\n');
    const r = await importMapFiles([file('lab.yml', yaml), file('lab #2.pgm', pgm)]);
    expect(r.ok, r.ok ? '' : r.message).toBe(true);
    if (!r.ok) return;
    expect(r.scene.name).toBe('lab');
    expect(r.scene.walls).toHaveLength(8);
    // The origin's yaw turns the map about its lower-left corner (1, 2): the 4 m wide image runs along +y.
    const xs = r.scene.walls.flatMap((q) => [q[0], q[2]]);
    const ys = r.scene.walls.flatMap((q) => [q[1], q[3]]);
    expect(Math.min(...xs)).toBeCloseTo(1 - 3, 6);
    expect(Math.max(...xs)).toBeCloseTo(1, 6);
    expect(Math.min(...ys)).toBeCloseTo(2, 6);
    expect(Math.max(...ys)).toBeCloseTo(2 + 4, 6);
    for (const p of [r.scene.start, r.scene.goal]) {
      expect(p.x).toBeGreaterThan(1 - 2.8);
      expect(p.x).toBeLessThan(1 - 0.2);
      expect(p.y).toBeGreaterThan(2.2);
      expect(p.y).toBeLessThan(5.8);
    }
  });

  it('takes the only PGM even when the browser renamed it, and says so', async () => {
    const g = roomGrid();
    const r = await importMapFiles([file('map.yaml', mapYaml(g, 'map.pgm')), file('map (1).pgm', occupancyToPgm(g))]);
    expect(r.ok && r.message).toMatch(/^Loaded map\.yaml \+ map \(1\)\.pgm \(as its image map\.pgm\)/);
  });

  it('refuses bad input with one sentence naming the file, and never reads a file too large for what it claims to be', async () => {
    const g = roomGrid();
    const yaml = mapYaml(g, 'map.pgm');
    const pgm = occupancyToPgm(g);
    const msg = async (files: GivenFile[]): Promise<string> => {
      const r = await importMapFiles(files);
      expect(r.ok).toBe(false);
      return r.ok ? '' : r.message;
    };
    expect(await msg([file('map.pgm', pgm)])).toBe('A ROS map is a .yaml and its .pgm: give both together (got only map.pgm)');
    expect(await msg([file('map.yaml', yaml)])).toBe('map.yaml needs its image map.pgm: pick or drop both files together');
    expect(await msg([file('a.yaml', yaml), file('b.yaml', yaml), file('map.pgm', pgm)])).toBe('One map at a time: got a.yaml, b.yaml');
    expect(await msg([file('map.yaml', yaml), file('x.pgm', pgm), file('y.pgm', pgm)])).toBe('map.yaml names map.pgm, which is not among x.pgm, y.pgm');

    const hugeYaml = file('map.yaml', yaml, MAX_MAP_YAML_BYTES + 1);
    expect(await msg([hugeYaml, file('map.pgm', pgm)])).toBe(`map.yaml: ${formatBytes(MAX_MAP_YAML_BYTES + 1)} is too large for a map YAML (at most ${formatBytes(MAX_MAP_YAML_BYTES)})`);
    expect(hugeYaml.reads).toBe(0);
    const hugePgm = file('map.pgm', pgm, MAX_PGM_BYTES + 1);
    expect(await msg([file('map.yaml', yaml), hugePgm])).toMatch(/^map\.pgm: 150\.0 MB is too large for a PGM map image \(at most 150\.0 MB\)$/);
    expect(hugePgm.reads).toBe(0);

    expect(await msg([file('map.yaml', 'image: map.pgm\nresolution: -1\norigin: [0, 0, 0]\n'), file('map.pgm', pgm)])).toBe('map.yaml was not loaded: line 2: resolution: must be positive, got -1');
    expect(await msg([file('map.yaml', 'image: map.png\nresolution: 0.05\norigin: [0, 0, 0]\n'), file('map.pgm', pgm)])).toBe(
      "map.yaml was not loaded: image: 'map.png' is not a PGM (rumbo reads .pgm map images)",
    );
    expect(await msg([file('map.yaml', yaml), file('map.pgm', 'P5\n10 10\n255\nshort')])).toBe('map.pgm was not loaded: PGM: 10×10 at 8 bits needs 100 bytes of pixels, has 5');
    // A map with no room for the robot: the reason, without the CLI's --start/--goal advice.
    const tight = { ...g, data: g.data.map((v) => (v === 0 ? 100 : v)) };
    tight.data[50 * 140 + 70] = 0;
    const noRoom = await msg([file('map.yaml', mapYaml(tight, 'map.pgm')), file('map.pgm', occupancyToPgm(tight))]);
    expect(noRoom).toMatch(/^map\.yaml was not loaded: no free place 0\.\d\d m from every wall and unknown cell for the robot$/);
    // A map half speckled (sensor noise kept as obstacles): too many walls to draw and simulate.
    const n = 700;
    const speckled: OccupancyGrid = { resolution: 0.05, originX: 0, originY: 0, width: n, height: n, data: new Int8Array(n * n) };
    for (let r = 0; r < n; r++) for (let c = 0; c < n; c++) if ((c < n / 2 && r % 3 === 0 && c % 3 === 0) || r === 0 || c === 0 || r === n - 1 || c === n - 1) speckled.data[r * n + c] = 100;
    const many = await msg([file('noisy.yaml', mapYaml(speckled, 'noisy.pgm')), file('noisy.pgm', occupancyToPgm(speckled))]);
    expect(many).toMatch(/^noisy\.yaml was not loaded: its occupied cells trace into \d+ walls, more than rumbo takes \(50000\); crop the map or lower its resolution$/);
  });

  it('the app\'s file reads: size checked first, read failures named', async () => {
    expect(tooLarge({ name: 'a.json', size: 10 }, 10, 'a scene')).toBeNull();
    expect(tooLarge({ name: 'a.json', size: 2_500_000 }, 1_000_000, 'a scene')).toBe('a.json: 2.5 MB is too large for a scene (at most 1.0 MB)');
    expect(await readTextFile(file('a.txt', 'hello'), 5, 'a note')).toEqual({ ok: true, value: 'hello' });
    expect(await readBytesFile(file('a.bin', new Uint8Array([1, 2])), 5, 'a blob')).toEqual({ ok: true, value: new Uint8Array([1, 2]) });
    const gone: GivenFile = { name: 'gone.log', size: 3, text: () => Promise.reject(new Error('NotFoundError')), arrayBuffer: () => Promise.reject(new Error('NotFoundError')) };
    expect(await readBytesFile(gone, 10, 'a log')).toEqual({ ok: false, message: 'gone.log: could not be read (NotFoundError)' });
    expect([formatBytes(900), formatBytes(12_345), formatBytes(4_500_000), formatBytes(2e9)]).toEqual(['900 B', '12.3 kB', '4.5 MB', '2.0 GB']);
  });
});
