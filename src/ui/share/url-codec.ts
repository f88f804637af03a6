import { strFromU8, strToU8, unzlibSync, zlibSync } from 'fflate';

/**
 * A run in the URL hash: `#run=<base64url(zlib(JSON))>`. The JSON is `{ scene, settings }`, so a
 * link reproduces the scene, its seed and the SLAM/planner choice. Decoding returns the raw
 * scene object: the caller validates it like any user file (a link is user input).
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

export type DecodeResult = { ok: true; run: SharedRun } | { ok: false; error: string } | { ok: 'none' };

/** Reads a location hash (with or without '#'). `none` when it carries no run. */
export function decodeRun(hash: string): DecodeResult {
  const h = hash.startsWith('#') ? hash.slice(1) : hash;
  const params = new URLSearchParams(h);
  const data = params.get(HASH_KEY);
  if (data === null || data === '') return { ok: 'none' };
  let json: string;
  try {
    json = strFromU8(unzlibSync(fromBase64Url(data)));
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
