import type { OccupancyGrid } from '../../core/types.js';

/**
 * ROS map_server maps: a YAML description plus a PGM image (http://wiki.ros.org/map_server).
 * rumbo writes trinary maps: free 254, occupied 0, unknown 205, top image row = highest y.
 * Pure functions over bytes and text; the Node file adapter is ./node.ts.
 */

export interface MapServerMeta {
  image: string;
  /** Cell edge [m]. */
  resolution: number;
  /** Pose of the lower-left pixel [x m, y m, yaw rad]. */
  origin: [number, number, number];
  negate: 0 | 1;
  occupiedThresh: number;
  freeThresh: number;
  mode: 'trinary' | 'scale' | 'raw';
}

/** map_server's defaults (its documentation's example values). */
export const DEFAULT_MAP_THRESHOLDS = Object.freeze({ occupiedThresh: 0.65, freeThresh: 0.196 });

export const PGM_FREE = 254;
export const PGM_OCCUPIED = 0;
export const PGM_UNKNOWN = 205;

/** Occupancy (percent, −1 unknown) → trinary PGM (binary P5), flipping rows so north is up. */
export function occupancyToPgm(grid: OccupancyGrid, thresholds = DEFAULT_MAP_THRESHOLDS): Uint8Array {
  const header = new TextEncoder().encode(`P5\n# rumbo occupancy grid, ${grid.resolution} m/cell\n${grid.width} ${grid.height}\n255\n`);
  const out = new Uint8Array(header.length + grid.width * grid.height);
  out.set(header, 0);
  let k = header.length;
  for (let row = grid.height - 1; row >= 0; row--) {
    const base = row * grid.width;
    for (let col = 0; col < grid.width; col++) {
      const v = grid.data[base + col]!;
      out[k++] = v < 0 ? PGM_UNKNOWN : v >= thresholds.occupiedThresh * 100 ? PGM_OCCUPIED : v <= thresholds.freeThresh * 100 ? PGM_FREE : PGM_UNKNOWN;
    }
  }
  return out;
}

export function mapYaml(grid: OccupancyGrid, imageName: string, thresholds = DEFAULT_MAP_THRESHOLDS): string {
  return [
    `image: ${imageName}`,
    `mode: trinary`,
    `resolution: ${grid.resolution}`,
    `origin: [${grid.originX}, ${grid.originY}, 0.0]`,
    `negate: 0`,
    `occupied_thresh: ${thresholds.occupiedThresh}`,
    `free_thresh: ${thresholds.freeThresh}`,
    '',
  ].join('\n');
}

/** Parses the flat YAML map_server writes; throws `line N: …` naming the key. */
export function parseMapYaml(text: string): MapServerMeta {
  const kv = new Map<string, { value: string; line: number }>();
  text.split('\n').forEach((raw, i) => {
    const t = raw.replace(/#.*$/, '').trim();
    if (t === '') return;
    const m = /^([A-Za-z_]+)\s*:\s*(.*)$/.exec(t);
    if (!m) throw new Error(`line ${i + 1}: expected 'key: value', got '${t.slice(0, 40)}'`);
    kv.set(m[1]!, { value: m[2]!.trim(), line: i + 1 });
  });
  const get = (k: string): { value: string; line: number } => {
    const v = kv.get(k);
    if (!v) throw new Error(`missing key '${k}'`);
    return v;
  };
  const numOf = (k: string, fallback?: number): number => {
    if (!kv.has(k) && fallback !== undefined) return fallback;
    const { value, line } = get(k);
    const x = Number(value);
    if (!Number.isFinite(x)) throw new Error(`line ${line}: ${k}: expected a number, got '${value}'`);
    return x;
  };
  const o = get('origin');
  const om = /^\[\s*([^,\]]+),\s*([^,\]]+),\s*([^,\]]+)\]$/.exec(o.value);
  const origin = om ? [Number(om[1]), Number(om[2]), Number(om[3])] : [];
  if (origin.length !== 3 || !origin.every(Number.isFinite)) throw new Error(`line ${o.line}: origin: expected [x, y, yaw], got '${o.value}'`);
  const mode = kv.get('mode')?.value ?? 'trinary';
  if (mode !== 'trinary' && mode !== 'scale' && mode !== 'raw') throw new Error(`line ${get('mode').line}: mode: expected trinary, scale or raw, got '${mode}'`);
  const negate = numOf('negate', 0);
  return {
    image: get('image').value.replace(/^["']|["']$/g, ''),
    resolution: numOf('resolution'),
    origin: origin as [number, number, number],
    negate: negate ? 1 : 0,
    occupiedThresh: numOf('occupied_thresh', DEFAULT_MAP_THRESHOLDS.occupiedThresh),
    freeThresh: numOf('free_thresh', DEFAULT_MAP_THRESHOLDS.freeThresh),
    mode,
  };
}

/** Parses a binary (P5) or ASCII (P2) PGM. */
export function parsePgm(bytes: Uint8Array): { width: number; height: number; maxVal: number; pixels: Uint8Array } {
  let i = 0;
  const tokens: string[] = [];
  const next = (): string => {
    for (;;) {
      while (i < bytes.length && /\s/.test(String.fromCharCode(bytes[i]!))) i++;
      if (bytes[i] === 0x23) {
        while (i < bytes.length && bytes[i] !== 0x0a) i++;
        continue;
      }
      break;
    }
    const s = i;
    while (i < bytes.length && !/\s/.test(String.fromCharCode(bytes[i]!))) i++;
    if (s === i) throw new Error('PGM: header ends early');
    return String.fromCharCode(...bytes.subarray(s, i));
  };
  const magic = next();
  if (magic !== 'P5' && magic !== 'P2') throw new Error(`PGM: expected magic P5 or P2, got '${magic.slice(0, 8)}'`);
  for (let k = 0; k < 3; k++) tokens.push(next());
  const [width, height, maxVal] = tokens.map(Number) as [number, number, number];
  if (!(width > 0 && height > 0 && maxVal > 0 && maxVal < 256)) throw new Error(`PGM: bad header '${tokens.join(' ')}' (8-bit only)`);
  const pixels = new Uint8Array(width * height);
  if (magic === 'P5') {
    i++; // the single whitespace after maxval
    if (bytes.length - i < pixels.length) throw new Error(`PGM: ${width}×${height} needs ${pixels.length} bytes, has ${bytes.length - i}`);
    pixels.set(bytes.subarray(i, i + pixels.length));
  } else {
    for (let k = 0; k < pixels.length; k++) pixels[k] = Number(next());
  }
  return { width, height, maxVal, pixels };
}

/** A map_server map back into an OccupancyGrid (occupied 100, free 0, unknown −1 in trinary mode). */
export function mapServerToGrid(meta: MapServerMeta, pgm: ReturnType<typeof parsePgm>): OccupancyGrid {
  const { width, height } = pgm;
  const data = new Int8Array(width * height);
  for (let row = 0; row < height; row++) {
    for (let col = 0; col < width; col++) {
      const v = pgm.pixels[row * width + col]! / pgm.maxVal;
      const p = meta.negate ? v : 1 - v;
      const cell = (height - 1 - row) * width + col;
      if (p > meta.occupiedThresh) data[cell] = 100;
      else if (p < meta.freeThresh) data[cell] = 0;
      else data[cell] = meta.mode === 'trinary' ? -1 : Math.round(p * 100);
    }
  }
  return { resolution: meta.resolution, originX: meta.origin[0], originY: meta.origin[1], width, height, data };
}
