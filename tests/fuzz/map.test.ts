/**
 * Fuzz: ROS map_server files (src/io/map). Random and mutated YAML descriptions and PGM images,
 * and the whole chain to a scene: every failure is a one-line MapFormatError, every success a
 * scene inside the limits.
 */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { MAX_COORDINATE_M, MAX_WALLS } from '../../src/core/limits.js';
import { MapFormatError, mapServerToGrid, mapYaml, occupancyToPgm, parseMapYaml, parsePgm } from '../../src/io/map/map-server.js';
import { sceneFromMap } from '../../src/io/map/scene-from-map.js';
import { budget, isOneLine } from './budget.js';

function expectMapError(fn: () => unknown): unknown {
  try {
    return fn();
  } catch (e) {
    expect(e).toBeInstanceOf(MapFormatError);
    expect(isOneLine((e as Error).message), (e as Error).message).toBe(true);
    return null;
  }
}

const goodYaml = mapYaml({ resolution: 0.05, originX: -1, originY: 2, width: 10, height: 10, data: new Int8Array(100) }, 'map.pgm');
const yamlValue = fc.oneof(fc.constantFrom('1e308', '-1e308', '0', '-0', '.nan', '.inf', '[]', '{}', '[1, 2]', '[1e308, 1e308, 1e308]', 'trinary', 'raw', '"x"', '~', '&a [*a]'), fc.double().map(String), fc.string({ maxLength: 12 }));
const mutatedYaml = fc
  .tuple(fc.array(fc.tuple(fc.nat(), yamlValue), { minLength: 1, maxLength: 3 }), fc.boolean())
  .map(([edits, dropLine]) => {
    const lines = goodYaml.trimEnd().split('\n');
    for (const [k, v] of edits) {
      const i = k % lines.length;
      if (dropLine) lines.splice(i, 1);
      else lines[i] = `${lines[i]!.split(':')[0]}: ${v}`;
    }
    return lines.join('\n');
  });

/** A small PGM (P5 or P2) of random pixels, possibly with a damaged header or body. */
const pgm = fc
  .record({
    w: fc.integer({ min: 1, max: 40 }),
    h: fc.integer({ min: 1, max: 40 }),
    seed: fc.uint8Array({ minLength: 1, maxLength: 64 }),
    ascii: fc.boolean(),
    cut: fc.option(fc.nat()),
    header: fc.option(fc.constantFrom('P5\n99999999 99999999\n255\n', 'P2\n-3 4\n255\n', 'P5\n4 4\n70000\n', 'P6\n4 4\n255\n', 'P5 4 4 0 ', '')),
  })
  .map(({ w, h, seed, ascii, cut, header }) => {
    const px = Array.from({ length: w * h }, (_, i) => [0, 254, 205, seed[i % seed.length]!][seed[(i * 7) % seed.length]! % 4]!);
    const body = ascii ? new TextEncoder().encode(`P2\n${w} ${h}\n255\n${px.join(' ')}\n`) : new Uint8Array([...new TextEncoder().encode(`P5\n${w} ${h}\n255\n`), ...px]);
    let bytes = header !== null ? new Uint8Array([...new TextEncoder().encode(header), ...body.subarray(12)]) : body;
    if (cut !== null) bytes = bytes.subarray(0, cut % (bytes.length + 1));
    return bytes;
  });

describe('fuzz: ROS map files', () => {
  it('map YAML, random or mutated: a description or a one-line MapFormatError', () => {
    fc.assert(fc.property(fc.oneof(fc.string({ maxLength: 300 }), mutatedYaml), (t) => void expectMapError(() => parseMapYaml(t))), budget(500));
  });

  it('PGM bytes, random or damaged: an image or a one-line MapFormatError', () => {
    fc.assert(fc.property(fc.oneof(fc.uint8Array({ maxLength: 500 }), pgm), (b) => void expectMapError(() => parsePgm(b))), budget(500));
  });

  it('a random map to a scene: a scene inside the limits, or a MapFormatError', () => {
    const meta = fc.record({ resolution: fc.constantFrom(0.01, 0.05, 0.5, 10, 1e4), x: fc.constantFrom(0, -50, 1e5, -2e5), yaw: fc.double({ min: -4, max: 4, noNaN: true }) });
    fc.assert(
      fc.property(pgm, meta, (bytes, m) => {
        const image = expectMapError(() => parsePgm(bytes)) as ReturnType<typeof parsePgm> | null;
        if (!image) return;
        const desc = parseMapYaml(`image: m.pgm\nresolution: ${m.resolution}\norigin: [${m.x}, 0, ${m.yaw}]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n`);
        const grid = mapServerToGrid(desc, image);
        const r = expectMapError(() => sceneFromMap(grid, { yaw: m.yaw, meta: desc }, 'm.yaml')) as ReturnType<typeof sceneFromMap> | null;
        if (!r) return;
        expect(r.scene.walls.length).toBeLessThanOrEqual(MAX_WALLS);
        for (const w of r.scene.walls) for (const v of w) expect(Math.abs(v)).toBeLessThanOrEqual(MAX_COORDINATE_M);
      }),
      budget(150),
    );
    // rumbo's own map reads back.
    expect(parsePgm(occupancyToPgm({ resolution: 0.05, originX: 0, originY: 0, width: 2, height: 2, data: Int8Array.from([0, 100, -1, 0]) })).width).toBe(2);
  });
});
