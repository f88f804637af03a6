/**
 * The command line's outputs, checked before any work starts and written so that a failure
 * loses nothing. Every command that writes a file calls `checkOutputs` with all its outputs and
 * inputs right after parsing its options: a directory, a missing or read-only directory, an
 * output that is one of the inputs or another output, are refused with one line before a byte
 * is read. The writers themselves (writeOutput here, the CARMEN, MCAP and map writers of
 * src/io/*\/node.ts) go through src/io/files/node.ts's AtomicFile: a temporary file beside the
 * target, renamed onto it only when the command succeeded.
 */
import { accessSync, closeSync, constants, existsSync, openSync, rmSync, statSync, type Stats } from 'node:fs';
import { basename, dirname, join, resolve } from 'node:path';
import { describeFsError, OutputBatch, writeFileAtomic } from '../io/files/node.js';

export { OutputBatch };
import { CliError } from './errors.js';

/** A file named on the command line, and the option that named it (`--out`, `--log`, …). */
export interface PathArg {
  option: string;
  path: string;
}

function statOrNull(path: string): Stats | null {
  try {
    return statSync(path);
  } catch {
    return null;
  }
}

/** Whether two paths name one file: the same inode when both exist, else the same absolute path. */
function sameFile(a: string, b: string): boolean {
  const sa = statOrNull(a);
  const sb = statOrNull(b);
  if (sa && sb) return sa.dev === sb.dev && sa.ino === sb.ino;
  return resolve(a) === resolve(b);
}

/** Why `path` cannot be written as a file, or null when it can. */
function unwritable(path: string): string | null {
  if (path === '') return 'an empty file name';
  const st = statOrNull(path);
  if (path.endsWith('/') || st?.isDirectory()) return 'is a directory; give a file name inside it';
  const dir = dirname(resolve(path));
  const ds = statOrNull(dir);
  if (!ds) return `the directory ${dirname(path)} does not exist`;
  if (!ds.isDirectory()) return `${dirname(path)} is not a directory`;
  try {
    accessSync(dir, constants.W_OK);
    if (st) accessSync(path, constants.W_OK);
  } catch (e) {
    return `cannot be written (${describeFsError(e)})`;
  }
  // The writers create a temporary file beside the target: try that now, not after the work
  // (permissions can say yes where the file system says no: read-only mounts, /proc).
  const probe = join(dir, `.${basename(path)}.${process.pid}.probe.tmp`);
  try {
    closeSync(openSync(probe, 'wx'));
    rmSync(probe, { force: true });
  } catch (e) {
    return `cannot create a file in ${dirname(path)} (${describeFsError(e)})`;
  }
  return null;
}

/**
 * Refuses, with one line, outputs that cannot be written, that are one of the command's
 * inputs (rumbo never writes over what it reads), or that are the same file twice.
 */
export function checkOutputs(outputs: readonly PathArg[], inputs: readonly PathArg[] = []): void {
  for (const [i, o] of outputs.entries()) {
    const why = unwritable(o.path);
    if (why) throw new CliError(`${o.option} ${o.path}: ${why}`);
    for (const input of inputs) {
      if (existsSync(input.path) && sameFile(o.path, input.path)) {
        throw new CliError(`${o.option} ${o.path} is the same file as ${input.option} ${input.path}: rumbo never writes over its input; give another name`);
      }
    }
    for (const other of outputs.slice(0, i)) {
      if (sameFile(o.path, other.path)) throw new CliError(`${o.option} ${o.path} is the same file as ${other.option} ${other.path}; give each output its own name`);
    }
  }
}

/** Writes a whole output file atomically (at the batch's commit when given); a failure is one line naming the file. */
export function writeOutput(path: string, data: string | Uint8Array, what = 'the output', batch?: OutputBatch): void {
  try {
    writeFileAtomic(path, data, batch);
  } catch (e) {
    throw new CliError(`${path}: cannot write ${what} (${describeFsError(e)})`);
  }
}

/** Commits the batch, or reports the file that could not be put in place. */
export function commitOutputs(batch: OutputBatch): void {
  try {
    batch.commit();
  } catch (e) {
    batch.abort();
    const err = e as NodeJS.ErrnoException;
    throw new CliError(`${err.path ?? 'an output'}: cannot put the output in place (${describeFsError(e)})`);
  }
}

/** `values[name]` as a PathArg when given (for checkOutputs). */
export function pathArgs(values: Record<string, unknown>, names: readonly string[]): PathArg[] {
  const out: PathArg[] = [];
  for (const n of names) {
    const v = values[n];
    if (typeof v === 'string') out.push({ option: `--${n}`, path: v });
  }
  return out;
}
