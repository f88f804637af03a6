/**
 * Node-only file edges shared by every reader and writer of the command line.
 *
 * Reading: `readBoundedFile` never reads more than its limit, whatever the path is — a
 * regular file is refused from its size before a byte is read, and a device or a pipe
 * (`/dev/zero`, stdin) is read in chunks and refused at the first byte past the limit.
 *
 * Writing: an `AtomicFile` writes beside its target (`.name.<pid>.<n>.tmp` in the same
 * directory, so the rename cannot cross file systems) and renames onto it only on `commit()`.
 * Until then the target keeps whatever it held; `abort()` — or the process ending first, by an
 * error or a signal — removes the temporary file. A failed command therefore never leaves a
 * half-written or truncated file behind.
 */
import { closeSync, fstatSync, lstatSync, openSync, readSync, realpathSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';

/** A file that could not be read within its limit, or at all; the message starts with its path. */
export class FileReadError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'FileReadError';
  }
}

/** What an fs error means to the user, in a few words. */
export function describeFsError(e: unknown): string {
  const code = (e as NodeJS.ErrnoException).code;
  switch (code) {
    case 'ENOENT':
      return 'no such file';
    case 'EISDIR':
      return 'is a directory';
    case 'ENOTDIR':
      return 'a part of the path is not a directory';
    case 'EACCES':
    case 'EPERM':
      return 'permission denied';
    case 'ENOSPC':
      return 'no space left on the device';
    case 'EROFS':
      return 'read-only file system';
    case 'EEXIST':
      return 'already exists';
    default:
      return code ?? (e as Error).message ?? String(e);
  }
}

const CHUNK = 1 << 20;

/**
 * The bytes of `path` (or of file descriptor 0 for '-'), at most `maxBytes` of them.
 * `what` names the kind of file in the message ("a scene file").
 */
export function readBoundedFile(path: string, maxBytes: number, what: string): Buffer {
  let fd: number;
  try {
    fd = path === '-' ? 0 : openSync(path, 'r');
  } catch (e) {
    throw new FileReadError(`${path}: ${describeFsError(e)}`);
  }
  const tooLarge = (n: string): FileReadError => new FileReadError(`${path}: too large for ${what}: ${n} bytes (at most ${maxBytes})`);
  try {
    const st = fstatSync(fd);
    if (st.isDirectory()) throw new FileReadError(`${path}: is a directory`);
    if (st.isFile() && st.size > maxBytes) throw tooLarge(String(st.size));
    const parts: Buffer[] = [];
    let total = 0;
    for (;;) {
      const buf = Buffer.allocUnsafe(Math.min(CHUNK, maxBytes + 1 - total));
      const n = readSync(fd, buf, 0, buf.length, null);
      if (n === 0) break;
      total += n;
      if (total > maxBytes) throw tooLarge(`more than ${maxBytes}`);
      parts.push(n === buf.length ? buf : buf.subarray(0, n));
    }
    return Buffer.concat(parts, total);
  } catch (e) {
    if (e instanceof FileReadError) throw e;
    throw new FileReadError(`${path}: ${describeFsError(e)}`);
  } finally {
    if (fd !== 0) closeSync(fd);
  }
}

/** Temporary files not yet committed or aborted: removed if the process ends first. */
const pending = new Set<string>();
let counter = 0;
let hooked = false;

function removeQuietly(path: string): void {
  try {
    rmSync(path, { force: true });
  } catch {
    // Nothing more can be done for it while exiting.
  }
}

function cleanupPending(): void {
  for (const p of pending) removeQuietly(p);
  pending.clear();
}

/** Once per process: remove pending temporaries on exit, and on Ctrl-C / kill before exiting as the signal would. */
function hookExit(): void {
  if (hooked) return;
  hooked = true;
  process.on('exit', cleanupPending);
  for (const [signal, code] of [
    ['SIGINT', 130],
    ['SIGTERM', 143],
    ['SIGHUP', 129],
  ] as const) {
    process.once(signal, () => {
      cleanupPending();
      process.exit(code);
    });
  }
}

function isSymlink(path: string): boolean {
  try {
    return lstatSync(path).isSymbolicLink();
  } catch {
    return false;
  }
}

export class AtomicFile {
  /** Where the data goes until commit(). */
  readonly tmpPath: string;
  private done = false;

  readonly target: string;

  constructor(target: string) {
    hookExit();
    // Through a symbolic link, to the file it names: the link stays a link.
    this.target = isSymlink(target) ? realpathSync(target) : target;
    this.tmpPath = join(dirname(this.target), `.${basename(this.target)}.${process.pid}.${++counter}.tmp`);
    pending.add(this.tmpPath);
  }

  /** Puts the written file in place of the target (one rename: the target is old or new, never half). */
  commit(): void {
    if (this.done) return;
    renameSync(this.tmpPath, this.target);
    pending.delete(this.tmpPath);
    this.done = true;
  }

  /** Drops what was written; the target is untouched. */
  abort(): void {
    if (this.done) return;
    removeQuietly(this.tmpPath);
    pending.delete(this.tmpPath);
    this.done = true;
  }
}

/**
 * The outputs of one command, put in place together: every file is written to its temporary
 * first, then commit() renames them all (renames in one directory do not fail for want of
 * space), so a command that fails while writing its third file leaves the first two as they
 * were too. Writers given a batch finish their temporary at close() and leave the rename to it.
 */
export class OutputBatch {
  private readonly files: AtomicFile[] = [];

  add(target: string): AtomicFile {
    const f = new AtomicFile(target);
    this.files.push(f);
    return f;
  }

  commit(): void {
    for (const f of this.files) f.commit();
  }

  abort(): void {
    for (const f of this.files) f.abort();
  }
}

/** Writes `data` to `path`, through `batch` when given (renamed at its commit), else at once. */
export function writeFileAtomic(path: string, data: string | Uint8Array, batch?: OutputBatch): void {
  const f = batch ? batch.add(path) : new AtomicFile(path);
  try {
    writeFileSync(f.tmpPath, data);
    if (!batch) f.commit();
  } catch (e) {
    f.abort();
    throw e;
  }
}
