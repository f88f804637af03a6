/**
 * The progress line of every long `rumbo` job, on stderr (results go to stdout or --out).
 *
 * On a terminal: one line redrawn in place with `\r` at most every 100 ms — percentage,
 * done/total, rate and time left when the total is known. When stderr is not a terminal
 * (a pipe, a CI log): a plain line every few seconds, so logs stay readable. `quiet`
 * prints nothing; the caller prints its own summary line at the end.
 */

export interface ProgressStream {
  write(s: string): unknown;
  isTTY?: boolean;
  columns?: number;
}

export interface ProgressOptions {
  /** Prefix, e.g. `slam grid`. */
  label: string;
  /** What is counted: 'bytes' prints MB; anything else is a count word ('scans', 's simulated'). */
  unit: string;
  /** Total in the same unit, when known (file size, --max-seconds). */
  total?: number;
  quiet?: boolean;
  stream?: ProgressStream;
  /** Milliseconds; injectable for tests. */
  now?: () => number;
  /** Minimum time between two plain (non-TTY) lines [ms]. */
  plainIntervalMs?: number;
  /** How to print the rate (units per second); default `N unit/s`. */
  rate?: (perSecond: number) => string;
}

const TTY_INTERVAL_MS = 100;

function clock(ms: number): string {
  if (!Number.isFinite(ms) || ms < 0) return '--:--';
  const s = Math.round(ms / 1000);
  const h = Math.floor(s / 3600);
  const m = Math.floor((s % 3600) / 60);
  const sec = s % 60;
  const mm = String(m).padStart(2, '0');
  const ss = String(sec).padStart(2, '0');
  return h > 0 ? `${h}:${mm}:${ss}` : `${mm}:${ss}`;
}

export class Progress {
  private readonly stream: ProgressStream;
  private readonly now: () => number;
  private readonly t0: number;
  private last: number;
  private drawn = false;
  private readonly tty: boolean;
  private readonly plainMs: number;

  constructor(private readonly o: ProgressOptions) {
    this.stream = o.stream ?? process.stderr;
    this.now = o.now ?? (() => performance.now());
    this.t0 = this.now();
    this.tty = this.stream.isTTY === true;
    this.plainMs = o.plainIntervalMs ?? 5000;
    // The first line comes one interval in: a job that ends sooner prints only its summary.
    this.last = this.t0;
  }

  /** The line for `done` units so far (and an extra note such as a scan count). */
  line(done: number, extra?: string): string {
    const elapsed = this.now() - this.t0;
    const rate = elapsed > 0 ? (done / elapsed) * 1000 : 0;
    const bytes = this.o.unit === 'bytes';
    const amount = (x: number): string => (bytes ? `${(x / 1e6).toFixed(1)}` : Number.isInteger(x) ? String(x) : x.toFixed(1));
    const unit = bytes ? 'MB' : this.o.unit;
    const parts: string[] = [];
    const total = this.o.total;
    if (total !== undefined && total > 0) {
      const frac = Math.min(1, done / total);
      parts.push(`${(frac * 100).toFixed(0).padStart(3)}%`, `${amount(done)}/${amount(total)} ${unit}`);
    } else parts.push(`${amount(done)} ${unit}`);
    parts.push(this.o.rate ? this.o.rate(rate) : `${bytes ? (rate / 1e6).toFixed(2) : rate.toFixed(rate < 10 ? 2 : 0)} ${unit}/s`);
    if (total !== undefined && total > 0 && rate > 0) parts.push(`${clock(((total - Math.min(done, total)) / rate) * 1000)} left`);
    else parts.push(`${clock(elapsed)} elapsed`);
    if (extra) parts.push(extra);
    return `${this.o.label}: ${parts.join(', ')}`;
  }

  /** Reports `done` units so far; cheap to call every step (it throttles itself). */
  update(done: number, extra?: string): void {
    if (this.o.quiet) return;
    const t = this.now();
    if (t - this.last < (this.tty ? TTY_INTERVAL_MS : this.plainMs)) return;
    this.last = t;
    const text = this.line(done, extra);
    if (this.tty) {
      // A terminal that reports no width (0) gets 80 columns.
      const width = Math.max(20, (this.stream.columns || 80) - 1);
      // \x1b[K clears what a longer previous line left behind.
      this.stream.write(`\r${text.slice(0, width)}\x1b[K`);
      this.drawn = true;
    } else this.stream.write(text + '\n');
  }

  /** Ends the progress line (a terminal's cursor goes back to a fresh line); prints `summary` if given. */
  finish(summary?: string): void {
    if (this.o.quiet) return;
    if (this.drawn) this.stream.write('\r\x1b[K');
    this.drawn = false;
    if (summary) this.stream.write(summary + '\n');
  }
}

/** Progress steps of a file read: the reader reads 1 MiB ahead, a gzipped log is a few of those. */
const COUNT_STEP = 64 * 1024;

/**
 * Passes a byte stream through, calling `onBytes` as each piece is consumed (pieces of at
 * most 64 kB, so a progress line over a few-MB gzipped log still moves smoothly).
 */
export async function* countBytes(source: AsyncIterable<Uint8Array>, onBytes: (n: number) => void): AsyncGenerator<Uint8Array> {
  for await (const chunk of source) {
    for (let off = 0; off < chunk.length; off += COUNT_STEP) {
      const piece = chunk.subarray(off, Math.min(chunk.length, off + COUNT_STEP));
      onBytes(piece.length);
      yield piece;
    }
  }
}
