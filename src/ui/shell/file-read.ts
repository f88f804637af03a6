/**
 * Reading a file the user gave the page (picker or drop), with its size checked before a byte
 * is read: a file too large for what it claims to be is refused with one sentence naming it,
 * and nothing is allocated for it. Every file read of the app's should go through here.
 */

/** What the page knows of a picked or dropped file (a File; tests pass plain objects). */
export interface GivenFile {
  readonly name: string;
  /** [bytes] */
  readonly size: number;
  text(): Promise<string>;
  arrayBuffer(): Promise<ArrayBuffer>;
}

export type FileRead<T> = { ok: true; value: T } | { ok: false; message: string };

/** Bytes as the user reads them: 900 B, 12.3 kB, 4.5 MB. */
export function formatBytes(n: number): string {
  if (n < 1000) return `${n} B`;
  if (n < 1e6) return `${(n / 1e3).toFixed(1)} kB`;
  if (n < 1e9) return `${(n / 1e6).toFixed(1)} MB`;
  return `${(n / 1e9).toFixed(1)} GB`;
}

/** Why `file` is too large to be `what` (at most `maxBytes`), or null when it is not. */
export function tooLarge(file: Pick<GivenFile, 'name' | 'size'>, maxBytes: number, what: string): string | null {
  if (file.size <= maxBytes) return null;
  return `${file.name}: ${formatBytes(file.size)} is too large for ${what} (at most ${formatBytes(maxBytes)})`;
}

async function readChecked<T>(file: GivenFile, maxBytes: number, what: string, read: () => Promise<T>): Promise<FileRead<T>> {
  const big = tooLarge(file, maxBytes, what);
  if (big) return { ok: false, message: big };
  try {
    return { ok: true, value: await read() };
  } catch (e) {
    // A file moved or deleted since it was picked, or a folder dropped as a file.
    return { ok: false, message: `${file.name}: could not be read (${(e as Error).message || 'unknown error'})` };
  }
}

/** The file as text (UTF-8), when it is at most `maxBytes`; `what` names the kind of file for the message ("a map YAML"). */
export function readTextFile(file: GivenFile, maxBytes: number, what: string): Promise<FileRead<string>> {
  return readChecked(file, maxBytes, what, () => file.text());
}

/** The file's bytes, when it is at most `maxBytes`. */
export function readBytesFile(file: GivenFile, maxBytes: number, what: string): Promise<FileRead<Uint8Array>> {
  return readChecked(file, maxBytes, what, async () => new Uint8Array(await file.arrayBuffer()));
}
