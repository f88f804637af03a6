import { describe, expect, it } from 'vitest';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { mapServerToGrid, mapYaml, occupancyToPgm, parseMapYaml, parsePgm } from '../../../src/io/map/map-server.js';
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
});
