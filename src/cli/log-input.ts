/**
 * A CARMEN log named on the command line, read the way every command reads one (`slam`,
 * `eval`, `log corrupt`, `log poses`): streamed, with every problem one line naming the file
 * and the line. Without --lenient the first unreadable line (a malformed field, a nan or inf
 * number) ends the command; with it, such lines are skipped and counted. Damage to the file
 * itself (cut or damaged gzip, a line without end, a compression bomb) always ends it. Stamps
 * that go backwards are warned about; a log without a single laser scan is an error.
 */
import { statSync } from 'node:fs';
import { CarmenParseError, formatCarmenError } from '../io/carmen/parse.js';
import { openCarmenFile } from '../io/carmen/node.js';
import { readCarmenEntries, type CarmenEntry } from '../io/carmen/reader.js';
import type { CarmenError, CarmenRecord } from '../io/carmen/types.js';
import { describeFsError } from '../io/files/node.js';
import { CliError } from './errors.js';
import { countBytes } from './progress.js';

export const LENIENT_OPTION = { lenient: { type: 'boolean' } } as const;

/** The --lenient line of a command's help. */
export const LENIENT_HELP = `--lenient    skip log lines that cannot be read (malformed, or a nan/inf number) and count them,
             instead of stopping at the first`;

export interface LogInputOptions {
  lenient?: boolean;
  /** Compressed bytes read so far (for a progress line). */
  onBytes?: (n: number) => void;
}

/** Which stamps must not go backwards: each sensor against itself. */
function stampStream(r: CarmenRecord): 'scan' | 'ODOM' | 'TRUEPOS' | null {
  if (r.type === 'FLASER' || r.type === 'ROBOTLASER1') return 'scan';
  if (r.type === 'ODOM' || r.type === 'TRUEPOS') return r.type;
  return null;
}

export class LogInput {
  /** Front-laser scans read (FLASER, ROBOTLASER1). */
  scans = 0;
  private readonly skipped: CarmenError[] = [];
  private skippedCount = 0;
  private backwards = 0;
  private firstBackwards = '';
  private readonly last = new Map<string, number>();
  /** Size of the file [bytes], for progress. */
  readonly size: number;

  constructor(
    readonly path: string,
    private readonly o: LogInputOptions = {},
  ) {
    let st;
    try {
      st = statSync(path);
    } catch (e) {
      throw new CliError(`${path}: ${describeFsError(e)}`);
    }
    if (st.isDirectory()) throw new CliError(`${path}: is a directory, not a log`);
    this.size = st.size;
  }

  /** Every record with its line; errors are CliErrors `file: line N: …`. */
  async *entries(): AsyncGenerator<CarmenEntry> {
    const bytes = this.o.onBytes ? countBytes(openCarmenFile(this.path), this.o.onBytes) : openCarmenFile(this.path);
    const onError = this.o.lenient
      ? (e: CarmenError): void => {
          this.skippedCount++;
          if (this.skipped.length === 0) this.skipped.push(e);
        }
      : undefined;
    try {
      for await (const entry of readCarmenEntries(bytes, onError ? { onError } : {})) {
        this.watchStamps(entry);
        yield entry;
      }
    } catch (e) {
      if (e instanceof CarmenParseError) throw new CliError(`${this.path}: ${e.message}${this.o.lenient || e.name === 'CarmenStreamError' ? '' : ' (--lenient skips such lines)'}`);
      const err = e as NodeJS.ErrnoException;
      if (err.code) throw new CliError(`${this.path}: cannot read the log (${describeFsError(e)})`);
      throw e;
    }
  }

  private watchStamps({ line, record }: CarmenEntry): void {
    const stream = stampStream(record);
    if (!stream || !('stamp' in record) || record.stamp === undefined) return;
    if (stream === 'scan') this.scans++;
    const prev = this.last.get(stream);
    if (prev !== undefined && record.stamp < prev) {
      if (this.backwards++ === 0) this.firstBackwards = `line ${line}: ${record.type} at ${record.stamp} s after ${prev} s`;
    }
    this.last.set(stream, record.stamp);
  }

  /**
   * After the last entry: the warnings (stamps going backwards, lines skipped) as lines for
   * stderr; throws when the log had no laser scan at all.
   */
  finish(): string[] {
    const out: string[] = [];
    if (this.skippedCount > 0) {
      out.push(`warning: ${this.path}: skipped ${this.skippedCount} unreadable line${this.skippedCount > 1 ? 's' : ''} (first: ${formatCarmenError(this.skipped[0]!)})`);
    }
    if (this.backwards > 0) {
      out.push(`warning: ${this.path}: stamps go backwards ${this.backwards} time${this.backwards > 1 ? 's' : ''} (first at ${this.firstBackwards}); the log is not in time order`);
    }
    if (this.scans === 0) {
      const why = this.skippedCount > 0 ? ` (${this.skippedCount} unreadable lines were skipped)` : '';
      throw new CliError(`${this.path}: no laser scans (FLASER or ROBOTLASER1 lines) in the log${why}`);
    }
    return out;
  }
}
