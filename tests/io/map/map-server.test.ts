import { describe, expect, it } from 'vitest';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { mapServerToGrid, mapYaml, occupancyToPgm, parseMapYaml, parsePgm, type MapServerMeta } from '../../../src/io/map/map-server.js';
import { readMapServerFiles, writeMapServerFiles } from '../../../src/io/map/node.js';
import type { OccupancyGrid } from '../../../src/core/types.js';

function grid(): OccupancyGrid {
  // 3 × 2 cells: bottom row [free, occupied, unknown], top row [unknown, 50 %, free].
  return { resolution: 0.05, originX: -1.5, originY: 2, width: 3, height: 2, data: Int8Array.from([0, 100, -1, -1, 50, 0]) };
}

describe('ROS map_server maps', () => {
  it('writes a trinary PGM with the top row first', () => {
    const pgm = parsePgm(occupancyToPgm(grid()));
    expect([pgm.width, pgm.height, pgm.maxVal]).toEqual([3, 2, 255]);
    expect(Array.from(pgm.pixels)).toEqual([205, 205, 254, 254, 0, 205]);
  });

  it('round-trips through YAML + PGM files', () => {
    const dir = mkdtempSync(join(tmpdir(), 'rumbo-map-'));
    const pgmPath = writeMapServerFiles(join(dir, 'out.yaml'), grid());
    expect(pgmPath).toBe(join(dir, 'out.pgm'));
    expect(readFileSync(join(dir, 'out.yaml'), 'utf8')).toMatch(/^image: out.pgm\nmode: trinary\nresolution: 0.05\norigin: \[-1.5, 2, 0.0\]/);
    const back = readMapServerFiles(join(dir, 'out.yaml'));
    expect(back).toMatchObject({ resolution: 0.05, originX: -1.5, originY: 2, width: 3, height: 2 });
    expect(Array.from(back.data)).toEqual([0, 100, -1, -1, -1, 0]); // 50 % is neither: unknown
  });

  it('reads ASCII PGMs and the map_server defaults', () => {
    const meta = parseMapYaml('image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n');
    expect(meta).toMatchObject({ negate: 0, occupiedThresh: 0.65, freeThresh: 0.196, mode: 'trinary' });
    const g = mapServerToGrid(meta, parsePgm(new TextEncoder().encode('P2\n# c\n2 1\n255\n0 254\n')));
    expect(Array.from(g.data)).toEqual([100, 0]);
  });

  it('names the line and key of a bad YAML and rejects bad PGMs', () => {
    expect(() => parseMapYaml('image: m.pgm\nresolution: fine\norigin: [0, 0, 0]')).toThrow(/^line 2: resolution: expected a number/);
    expect(() => parseMapYaml('image: m.pgm\nresolution: 1\norigin: [0, 0]')).toThrow(/^line 3: origin/);
    expect(() => parseMapYaml('resolution: 1\norigin: [0, 0, 0]')).toThrow(/missing key 'image'/);
    expect(() => parsePgm(new TextEncoder().encode('P6\n1 1\n255\n'))).toThrow(/magic/);
    expect(() => parsePgm(new TextEncoder().encode('P5\n4 4\n255\nab'))).toThrow(/needs 16 bytes/);
    expect(mapYaml(grid(), 'x.pgm')).toContain('free_thresh: 0.196');
  });

  it('reads the YAML map_server reads: block lists, quoted values, a # inside a quoted name, comments', () => {
    const meta = parseMapYaml(
      ['image: "my map #3.pgm"  # the image', "mode: 'scale'", 'resolution: 0.025', 'origin:', '  - -12.5', '  - 3', '  - 1.5707963', 'negate: true', 'occupied_thresh: 0.8', 'free_thresh: 0.1', 'extra_key: ignored'].join('\n'),
    );
    expect(meta).toEqual({ image: 'my map #3.pgm', mode: 'scale', resolution: 0.025, origin: [-12.5, 3, 1.5707963], negate: 1, occupiedThresh: 0.8, freeThresh: 0.1 });
    // rumbo's own writer quotes a name that needs it, and reads it back.
    const text = mapYaml(grid(), 'run 1: #a.pgm');
    expect(text).toMatch(/^image: "run 1: #a\.pgm"\n/);
    expect(parseMapYaml(text).image).toBe('run 1: #a.pgm');
  });

  it('says line and key of a bad value, and refuses thresholds the wrong way round', () => {
    expect(() => parseMapYaml('image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: colour\n')).toThrow(/^line 4: mode: expected trinary, scale or raw, got 'colour'/);
    expect(() => parseMapYaml('image: m.pgm\nresolution: 0.1\norigin:\n  - 0\n  - x\n  - 0\n')).toThrow(/^line 4: origin: expected \[x, y, yaw\]/);
    expect(() => parseMapYaml('image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n')).toThrow(/^line 2: resolution: must be positive/);
    expect(() => parseMapYaml('image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n')).toThrow(/^line 4: free_thresh: must be below occupied_thresh/);
    expect(() => parseMapYaml('image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 2\n')).toThrow(/^line 4: negate: expected 0 or 1/);
    expect(() => parseMapYaml('image: [m.pgm\n')).toThrow(/^line \d+: YAML syntax error/);
    expect(() => parseMapYaml('image: a\nimage: b\nresolution: 1\norigin: [0,0,0]')).toThrow(/YAML syntax error/);
  });

  const base: MapServerMeta = { image: 'm.pgm', resolution: 0.1, origin: [0, 0, 0], negate: 0, occupiedThresh: 0.65, freeThresh: 0.196, mode: 'trinary' };
  const row = (text: string) => parsePgm(new TextEncoder().encode(text));

  it('converts pixels the way map_server does in every mode, with and without negate', () => {
    // p = (255 − v) / 255: 0 → 1 (occupied), 100 → 0.61, 128 → 0.5, 200 → 0.22, 254 → 0.004 (free).
    const pgm = row('P2\n5 1\n255\n0 100 128 200 254\n');
    expect(Array.from(mapServerToGrid(base, pgm).data)).toEqual([100, -1, -1, -1, 0]);
    const scaled = Array.from(mapServerToGrid({ ...base, mode: 'scale' }, pgm).data);
    expect(scaled[0]).toBe(100);
    expect(scaled[4]).toBe(0);
    expect(scaled.slice(1, 4)).toEqual([Math.round((99 * (155 / 255 - 0.196)) / (0.65 - 0.196)), Math.round((99 * (127 / 255 - 0.196)) / (0.65 - 0.196)), Math.round((99 * (55 / 255 - 0.196)) / (0.65 - 0.196))]);
    // Negated first: 200 reads as 55, p = 0.78, occupied.
    expect(Array.from(mapServerToGrid({ ...base, negate: 1 }, pgm).data)).toEqual([0, -1, -1, 100, 100]);
    // raw: the pixel is the value; above 100 is unknown.
    expect(Array.from(mapServerToGrid({ ...base, mode: 'raw' }, row('P2\n4 1\n255\n0 42 100 255\n')).data)).toEqual([0, 42, 100, -1]);
  });

  it('reads 16-bit PGMs, binary (big-endian) and ASCII', () => {
    const bin = new Uint8Array([...new TextEncoder().encode('P5\n3 1\n65535\n'), 0x00, 0x00, 0xff, 0xff, 0x80, 0x00]);
    const p = parsePgm(bin);
    expect(p.maxVal).toBe(65535);
    expect(Array.from(p.pixels)).toEqual([0, 65535, 32768]);
    expect(Array.from(mapServerToGrid(base, p).data)).toEqual([100, 0, -1]);
    expect(Array.from(parsePgm(new TextEncoder().encode('P2\n2 1\n1023\n1023 0')).pixels)).toEqual([1023, 0]);
  });

  it('refuses a header claiming more pixels than it reads, before allocating, and names a bad pixel', () => {
    expect(() => parsePgm(new TextEncoder().encode('P5\n1000000000 1000000000\n255\n'))).toThrow(/width: expected an integer in 1\.\.50000, got '1000000000'/);
    expect(() => parsePgm(new TextEncoder().encode('P5\n40000 40000\n255\n'))).toThrow(/1600000000 pixels is more than rumbo reads/);
    expect(() => parsePgm(new TextEncoder().encode('P5\n2 2\n70000\n'))).toThrow(/maxval: expected an integer in 1\.\.65535/);
    expect(() => parsePgm(new TextEncoder().encode('P2\n2 2\n255\n1 2\n3 999\n'))).toThrow(/pixel 3 \(row 1, column 1\), line 5: expected 0\.\.255, got '999'/);
    expect(() => parsePgm(new TextEncoder().encode('P2\n2 2\n255\n1 2\n'))).toThrow(/pixel 2 .*missing \(4 pixels expected\)/);
    expect(() => parsePgm(new Uint8Array([...new TextEncoder().encode('P5\n2 1\n100\n'), 5, 200]))).toThrow(/pixel 1 .* is 200, above maxval 100/);
  });
});
