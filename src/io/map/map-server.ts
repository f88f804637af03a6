import { isMap, isSeq, LineCounter, parseDocument, type Node as YamlNode } from 'yaml';
import type { OccupancyGrid } from '../../core/types.js';

/**
 * ROS map_server maps: a YAML description plus a PGM image (http://wiki.ros.org/map_server,
 * nav2_map_server). rumbo writes trinary maps: free 254, occupied 0, unknown 205, top image
 * row = highest y. It reads what map_server reads: every mode (trinary, scale, raw),
 * `negate`, the thresholds, an `origin` with a yaw, PGM P5 and P2 at 8 or 16 bits.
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

/**
 * Largest image rumbo reads: 25 million pixels (5000 × 5000: 250 m × 250 m at 5 cm). A
 * header claiming more is refused before anything is allocated.
 */
export const MAX_PGM_PIXELS = 25_000_000;
/** Largest width or height [pixels]. */
export const MAX_PGM_SIDE = 50_000;
/** A map description is a few hundred bytes; a megabyte is not a map YAML. */
export const MAX_MAP_YAML_BYTES = 1 << 20;
/** Largest PGM file: a 16-bit ASCII PGM spends up to 6 bytes per pixel. */
export const MAX_PGM_BYTES = MAX_PGM_PIXELS * 6 + 4096;

/** A bad map file: the message names the line or field; the caller adds the file name. */
export class MapFormatError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'MapFormatError';
  }
}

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

/** A YAML scalar as map_server's yaml-cpp reads it: plain when safe, else double-quoted. */
function yamlString(s: string): string {
  return /^[A-Za-z0-9_./-][A-Za-z0-9_./ -]*$/.test(s) && !s.endsWith(' ') ? s : JSON.stringify(s);
}

export function mapYaml(grid: OccupancyGrid, imageName: string, thresholds = DEFAULT_MAP_THRESHOLDS): string {
  return [
    `image: ${yamlString(imageName)}`,
    `mode: trinary`,
    `resolution: ${grid.resolution}`,
    `origin: [${grid.originX}, ${grid.originY}, 0.0]`,
    `negate: 0`,
    `occupied_thresh: ${thresholds.occupiedThresh}`,
    `free_thresh: ${thresholds.freeThresh}`,
    '',
  ].join('\n');
}

/**
 * Parses a map_server YAML (any YAML: flow or block lists, quoted or plain scalars,
 * comments). Unknown keys are ignored, as map_server does. Throws MapFormatError
 * `line N: key: …`.
 */
export function parseMapYaml(text: string): MapServerMeta {
  const lineCounter = new LineCounter();
  const doc = parseDocument(text, { lineCounter, uniqueKeys: true, prettyErrors: false });
  if (doc.errors.length > 0) {
    const e = doc.errors[0]!;
    const line = lineCounter.linePos(e.pos[0]).line;
    throw new MapFormatError(`line ${line}: YAML syntax error: ${e.message.split('\n')[0]}`);
  }
  const root = doc.contents;
  if (!isMap(root)) throw new MapFormatError('expected a YAML mapping of keys (image, resolution, origin, …)');
  const lineOf = (node: YamlNode | null | undefined): number => (node?.range ? lineCounter.linePos(node.range[0]).line : 1);
  const nodeOf = (k: string): YamlNode | undefined => (root.get(k, true) as YamlNode | undefined) ?? undefined;
  const where = (k: string): string => `line ${lineOf(nodeOf(k))}: ${k}`;
  const has = (k: string): boolean => root.has(k);
  const scalar = (k: string): unknown => {
    const n = nodeOf(k);
    return n && 'value' in n ? (n as { value: unknown }).value : undefined;
  };
  const num = (k: string, fallback?: number): number => {
    if (!has(k)) {
      if (fallback !== undefined) return fallback;
      throw new MapFormatError(`missing key '${k}'`);
    }
    const v = scalar(k);
    const x = typeof v === 'number' ? v : typeof v === 'string' && v.trim() !== '' ? Number(v) : NaN;
    if (!Number.isFinite(x)) throw new MapFormatError(`${where(k)}: expected a number, got '${String(v).slice(0, 40)}'`);
    return x;
  };

  if (!has('image')) throw new MapFormatError("missing key 'image'");
  const image = scalar('image');
  if (typeof image !== 'string' || image.trim() === '') throw new MapFormatError(`${where('image')}: expected a file name`);

  const resolution = num('resolution');
  if (!(resolution > 0)) throw new MapFormatError(`${where('resolution')}: must be positive, got ${resolution}`);

  if (!has('origin')) throw new MapFormatError("missing key 'origin'");
  const on = nodeOf('origin');
  const items = isSeq(on) ? on.items.map((it) => (it && typeof it === 'object' && 'value' in it ? (it as { value: unknown }).value : undefined)) : [];
  const origin = items.map((v) => (typeof v === 'number' ? v : NaN));
  if (origin.length !== 3 || !origin.every(Number.isFinite)) throw new MapFormatError(`${where('origin')}: expected [x, y, yaw] (three numbers)`);

  let mode: MapServerMeta['mode'] = 'trinary';
  if (has('mode')) {
    const m = scalar('mode');
    if (m !== 'trinary' && m !== 'scale' && m !== 'raw') throw new MapFormatError(`${where('mode')}: expected trinary, scale or raw, got '${String(m).slice(0, 40)}'`);
    mode = m;
  }
  let negate: 0 | 1 = 0;
  if (has('negate')) {
    const n = scalar('negate');
    if (n === 0 || n === false) negate = 0;
    else if (n === 1 || n === true) negate = 1;
    else throw new MapFormatError(`${where('negate')}: expected 0 or 1, got '${String(n).slice(0, 40)}'`);
  }
  const occupiedThresh = num('occupied_thresh', DEFAULT_MAP_THRESHOLDS.occupiedThresh);
  const freeThresh = num('free_thresh', DEFAULT_MAP_THRESHOLDS.freeThresh);
  if (!(occupiedThresh >= 0 && occupiedThresh <= 1)) throw new MapFormatError(`${where('occupied_thresh')}: must be in [0, 1], got ${occupiedThresh}`);
  if (!(freeThresh >= 0 && freeThresh <= 1)) throw new MapFormatError(`${where('free_thresh')}: must be in [0, 1], got ${freeThresh}`);
  if (freeThresh >= occupiedThresh) throw new MapFormatError(`${where('free_thresh')}: must be below occupied_thresh (${freeThresh} ≥ ${occupiedThresh})`);
  return { image, resolution, origin: origin as [number, number, number], negate, occupiedThresh, freeThresh, mode };
}

export interface Pgm {
  width: number;
  height: number;
  maxVal: number;
  /** Row-major from the top row; 16-bit when maxVal > 255. */
  pixels: Uint8Array | Uint16Array;
}

function isSpace(b: number): boolean {
  return b === 0x20 || b === 0x09 || b === 0x0a || b === 0x0d || b === 0x0b || b === 0x0c;
}

/**
 * Parses a binary (P5) or ASCII (P2) PGM, 8 or 16 bits per pixel (16-bit P5 is big-endian,
 * as the Netpbm spec says). Throws MapFormatError naming the header field or the pixel.
 */
export function parsePgm(bytes: Uint8Array): Pgm {
  let i = 0;
  let line = 1;
  /** Next whitespace-separated token, skipping '#' comments; null at the end. */
  const next = (): string | null => {
    for (;;) {
      while (i < bytes.length && isSpace(bytes[i]!)) {
        if (bytes[i] === 0x0a) line++;
        i++;
      }
      if (bytes[i] === 0x23) {
        while (i < bytes.length && bytes[i] !== 0x0a) i++;
        continue;
      }
      break;
    }
    const s = i;
    // A token longer than 20 characters is not a number a PGM needs.
    while (i < bytes.length && !isSpace(bytes[i]!) && bytes[i] !== 0x23 && i - s <= 20) i++;
    if (s === i) return null;
    return String.fromCharCode(...bytes.subarray(s, i));
  };
  const magic = next();
  if (magic !== 'P5' && magic !== 'P2') throw new MapFormatError(`PGM: expected magic P5 or P2, got '${(magic ?? '').slice(0, 8)}'`);
  const field = (name: string, max: number): number => {
    const t = next();
    if (t === null) throw new MapFormatError(`PGM header: ${name}: missing (the header ends early)`);
    const x = /^\d+$/.test(t) ? Number(t) : NaN;
    if (!(x >= 1 && x <= max)) throw new MapFormatError(`PGM header, line ${line}: ${name}: expected an integer in 1..${max}, got '${t}'`);
    return x;
  };
  const width = field('width', MAX_PGM_SIDE);
  const height = field('height', MAX_PGM_SIDE);
  const maxVal = field('maxval', 65535);
  if (width * height > MAX_PGM_PIXELS) {
    throw new MapFormatError(`PGM header: ${width}×${height} = ${width * height} pixels is more than rumbo reads (${MAX_PGM_PIXELS})`);
  }
  const n = width * height;
  const wide = maxVal > 255;
  const pixels = wide ? new Uint16Array(n) : new Uint8Array(n);
  if (magic === 'P5') {
    i++; // the single whitespace after maxval
    const need = n * (wide ? 2 : 1);
    if (bytes.length - i < need) throw new MapFormatError(`PGM: ${width}×${height} at ${wide ? 16 : 8} bits needs ${need} bytes of pixels, has ${Math.max(0, bytes.length - i)}`);
    if (wide) for (let k = 0; k < n; k++) pixels[k] = (bytes[i + 2 * k]! << 8) | bytes[i + 2 * k + 1]!;
    else pixels.set(bytes.subarray(i, i + n));
  } else {
    for (let k = 0; k < n; k++) {
      const t = next();
      const x = t !== null && /^\d+$/.test(t) ? Number(t) : NaN;
      if (!(x >= 0 && x <= maxVal)) {
        const where = `pixel ${k} (row ${Math.floor(k / width)}, column ${k % width}), line ${line}`;
        throw new MapFormatError(t === null ? `PGM: ${where}: missing (${n} pixels expected)` : `PGM: ${where}: expected 0..${maxVal}, got '${t}'`);
      }
      pixels[k] = x;
    }
  }
  for (let k = 0; k < (magic === 'P5' ? n : 0); k++) {
    if (pixels[k]! > maxVal) throw new MapFormatError(`PGM: pixel ${k} (row ${Math.floor(k / width)}, column ${k % width}) is ${pixels[k]}, above maxval ${maxVal}`);
  }
  return { width, height, maxVal, pixels };
}

/**
 * A map_server map into an OccupancyGrid (percent, −1 unknown), as map_server does it: with
 * p = (maxval − v) / maxval (v negated first when `negate`), trinary gives 100 above
 * occupied_thresh, 0 below free_thresh, else −1; scale gives the in-between values as
 * 1..99 linearly; raw takes the pixel as the value (0..100, anything else unknown; 16-bit
 * images are first scaled to 0..255). The origin's yaw is not part of an OccupancyGrid:
 * callers that place the map in the world use `meta.origin[2]`.
 */
export function mapServerToGrid(meta: MapServerMeta, pgm: Pgm): OccupancyGrid {
  const { width, height, maxVal } = pgm;
  const data = new Int8Array(width * height);
  const occT = meta.occupiedThresh;
  const freeT = meta.freeThresh;
  for (let row = 0; row < height; row++) {
    for (let col = 0; col < width; col++) {
      let v = pgm.pixels[row * width + col]!;
      if (meta.negate) v = maxVal - v;
      const cell = (height - 1 - row) * width + col;
      if (meta.mode === 'raw') {
        const r = maxVal > 255 ? Math.round((v * 255) / maxVal) : v;
        data[cell] = r <= 100 ? r : -1;
        continue;
      }
      const p = (maxVal - v) / maxVal;
      if (p > occT) data[cell] = 100;
      else if (p < freeT) data[cell] = 0;
      else if (meta.mode === 'trinary') data[cell] = -1;
      else data[cell] = Math.min(99, Math.max(1, Math.round((99 * (p - freeT)) / (occT - freeT))));
    }
  }
  return { resolution: meta.resolution, originX: meta.origin[0], originY: meta.origin[1], width, height, data };
}
