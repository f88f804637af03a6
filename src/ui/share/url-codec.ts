import { strFromU8, strToU8, Unzlib, zlibSync } from 'fflate';
import { MAX_LINK_CHARS, MAX_LINK_INFLATED_BYTES } from '../../core/limits.js';

/**
 * A run in the URL hash: `#run=<base64url(zlib(JSON))>`. The JSON is `{ scene, settings }`, so a
 * link reproduces the scene, its seed and the SLAM/planner choice. Decoding returns the raw
 * scene object: the caller validates it like any user file (a link is user input).
 *
 * A link is bounded before it costs anything (src/core/limits.ts): at most MAX_LINK_CHARS
 * characters, inflated a slice at a time and abandoned as soon as it passes
 * MAX_LINK_INFLATED_BYTES, so a 1 MB link that would inflate to a gigabyte is refused after a
 * few milliseconds instead of freezing the tab on every reload.
 */
export interface SharedRun {
  scene: unknown;
  settings?: Record<string, unknown>;
}

export const HASH_KEY = 'run';

function toBase64Url(bytes: Uint8Array): string {
  let bin = '';
  // fromCharCode takes its bytes as arguments: a chunk at a time stays under the engines' argument limit.
  const CHUNK = 0x8000;
  for (let i = 0; i < bytes.length; i += CHUNK) bin += String.fromCharCode(...bytes.subarray(i, i + CHUNK));
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(s: string): Uint8Array {
  const b64 = s.replace(/-/g, '+').replace(/_/g, '/') + '==='.slice((s.length + 3) % 4);
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

export function encodeRun(run: SharedRun): string {
  const json = JSON.stringify(run);
  // Best compression: a link is made once and should stay short enough to paste anywhere.
  return `${HASH_KEY}=${toBase64Url(zlibSync(strToU8(json), { level: 9 }))}`;
}

/** Compressed bytes per push: at most ~1000× this comes out of one push before the cap is checked. */
const INFLATE_SLICE = 4096;

/** zlib data inflated up to `max` bytes; null when it would be more. Throws on damaged data. */
export function inflateCapped(data: Uint8Array, max: number): Uint8Array | null {
  const parts: Uint8Array[] = [];
  let total = 0;
  let ended = false;
  const z = new Unzlib((chunk, final) => {
    total += chunk.length;
    if (total <= max) parts.push(chunk);
    if (final) ended = true;
  });
  for (let i = 0; i < data.length && total <= max; i += INFLATE_SLICE) z.push(data.subarray(i, i + INFLATE_SLICE), i + INFLATE_SLICE >= data.length);
  if (total > max) return null;
  if (!ended) throw new Error('unexpected end of data');
  const out = new Uint8Array(total);
  let k = 0;
  for (const p of parts) {
    out.set(p, k);
    k += p.length;
  }
  return out;
}

export type DecodeResult = { ok: true; run: SharedRun } | { ok: false; error: string } | { ok: 'none' };

/** Reads a location hash (with or without '#'). `none` when it carries no run. */
export function decodeRun(hash: string): DecodeResult {
  const h = hash.startsWith('#') ? hash.slice(1) : hash;
  if (h.length > MAX_LINK_CHARS + 1024) return { ok: false, error: `the link is ${h.length} characters long, more than rumbo reads (${MAX_LINK_CHARS})` };
  const params = new URLSearchParams(h);
  const data = params.get(HASH_KEY);
  if (data === null || data === '') return { ok: 'none' };
  if (data.length > MAX_LINK_CHARS) return { ok: false, error: `the link is ${data.length} characters long, more than rumbo reads (${MAX_LINK_CHARS})` };
  let json: string;
  try {
    const bytes = inflateCapped(fromBase64Url(data), MAX_LINK_INFLATED_BYTES);
    if (!bytes) return { ok: false, error: `the link's scene inflates to more than ${MAX_LINK_INFLATED_BYTES} bytes, more than a scene may be` };
    json = strFromU8(bytes);
  } catch {
    return { ok: false, error: 'the link is damaged (its scene data does not decompress); was it cut short?' };
  }
  let obj: unknown;
  try {
    obj = JSON.parse(json);
  } catch (e) {
    return { ok: false, error: `the link's scene is not valid JSON (${(e as Error).message})` };
  }
  if (typeof obj !== 'object' || obj === null || !('scene' in obj)) {
    return { ok: false, error: 'the link carries no scene' };
  }
  const run = obj as SharedRun;
  if (run.settings !== undefined && (typeof run.settings !== 'object' || run.settings === null)) {
    return { ok: false, error: 'the link has malformed settings' };
  }
  return { ok: true, run };
}
