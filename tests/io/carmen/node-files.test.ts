import { mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { gunzipSync } from 'node:zlib';
import { afterEach, beforeEach, describe, expect, it } from 'vitest';
import { formatCarmenRecord } from '../../../src/io/carmen/format.js';
import { createCarmenFileWriter, openCarmenFile, readCarmenFile, readCarmenFileEntries } from '../../../src/io/carmen/node.js';
import type { CarmenRecord } from '../../../src/io/carmen/types.js';
import { OutputBatch } from '../../../src/io/files/node.js';
import { failure } from '../failure.js';

let dir = '';
beforeEach(() => {
  dir = mkdtempSync(join(tmpdir(), 'rumbo-carmen-node-'));
});
afterEach(() => {
  rmSync(dir, { recursive: true, force: true });
});

const odom = (i: number, pad = ''): CarmenRecord => ({
  type: 'ODOM',
  pose: { x: i / 8, y: -i / 4, theta: 0.5 },
  tv: 0.25,
  rv: 0,
  accel: 0,
  stamp: i,
  host: `h${pad}`,
  loggerStamp: i,
});
const records = (n: number, pad = ''): CarmenRecord[] => Array.from({ length: n }, (_, i) => odom(i, pad));
const textOf = (recs: CarmenRecord[]): string => recs.map(formatCarmenRecord).join('\n') + '\n';

async function writeAll(path: string, recs: CarmenRecord[], batch?: OutputBatch): Promise<void> {
  const w = createCarmenFileWriter(path, batch);
  for (const r of recs) await w.write(r);
  await w.close();
}

async function readAll(path: string): Promise<CarmenRecord[]> {
  const out: CarmenRecord[] = [];
  for await (const r of readCarmenFile(path)) out.push(r);
  return out;
}

describe('CARMEN files on disk', () => {
  it('a plain log is written line by line, across write batches, and read back the same with its line numbers', async () => {
    const path = join(dir, 'run.log');
    const recs = records(600);
    await writeAll(path, recs);
    expect(readFileSync(path, 'utf8')).toBe(textOf(recs));
    expect(await readAll(path)).toEqual(recs);
    const lines: number[] = [];
    for await (const e of readCarmenFileEntries(path)) lines.push(e.line);
    expect(lines).toEqual(recs.map((_, i) => i + 1));
    expect(readdirSync(dir)).toEqual(['run.log']);
  });

  it('exactly one full batch, and none at all, are written without blank lines', async () => {
    const path = join(dir, 'a.log');
    await writeAll(path, records(256));
    expect(readFileSync(path, 'utf8')).toBe(textOf(records(256)));
    await writeAll(path, []);
    expect(readFileSync(path, 'utf8')).toBe('');
  });

  it('a .gz name is gzipped and reads back the same; another name is plain text', async () => {
    const gz = join(dir, 'run.log.gz');
    const recs = records(20_000);
    await writeAll(gz, recs);
    const bytes = readFileSync(gz);
    expect([bytes[0], bytes[1]]).toEqual([0x1f, 0x8b]);
    expect(gunzipSync(bytes).toString('utf8')).toBe(textOf(recs));
    expect(await readAll(gz)).toEqual(recs);
    const plain = join(dir, 'gz.log');
    await writeAll(plain, recs.slice(0, 3));
    expect(readFileSync(plain, 'utf8')).toBe(textOf(recs.slice(0, 3)));
  });

  it('a large file is complete as soon as close() returns', async () => {
    const path = join(dir, 'big.log');
    const recs = records(30_000, 'x'.repeat(200));
    await writeAll(path, recs);
    expect(readFileSync(path, 'utf8')).toBe(textOf(recs));
  });

  it('the old file stays until close(); with a batch, until the batch commits', async () => {
    const path = join(dir, 'run.log');
    writeFileSync(path, 'old\n');
    const w = createCarmenFileWriter(path);
    for (const r of records(300)) await w.write(r);
    expect(readFileSync(path, 'utf8')).toBe('old\n');
    await w.close();
    expect(readFileSync(path, 'utf8')).toBe(textOf(records(300)));

    const batch = new OutputBatch();
    await writeAll(path, records(2), batch);
    expect(readFileSync(path, 'utf8')).toBe(textOf(records(300)));
    batch.commit();
    expect(readFileSync(path, 'utf8')).toBe(textOf(records(2)));
    expect(readdirSync(dir)).toEqual(['run.log']);
  });

  it('abort() keeps the old file and leaves no temporary file, right after opening or after writing', async () => {
    const path = join(dir, 'run.log.gz');
    writeFileSync(path, 'old\n');
    await createCarmenFileWriter(path).abort();
    const w = createCarmenFileWriter(path);
    for (const r of records(1000)) await w.write(r);
    await w.abort();
    expect(readFileSync(path, 'utf8')).toBe('old\n');
    expect(readdirSync(dir)).toEqual(['run.log.gz']);
  });

  it('write() waits while the file catches up (back-pressure) and then goes on', async () => {
    const path = join(dir, 'slow.log');
    const w = createCarmenFileWriter(path);
    const recs = records(256, 'y'.repeat(4000));
    for (const r of recs.slice(0, 255)) await w.write(r);
    let done = false;
    const last = w.write(recs[255]!).then(() => {
      done = true;
    });
    for (let i = 0; i < 5; i++) await Promise.resolve();
    expect(done).toBe(false);
    await last;
    await w.close();
    expect(readFileSync(path, 'utf8')).toBe(textOf(recs));
  });

  it('a file that cannot be created fails the write that flushes the first batch, then close(), and leaves nothing', async () => {
    const path = join(dir, 'no-such-dir', 'run.log');
    const w = createCarmenFileWriter(path);
    await new Promise((r) => setTimeout(r, 300)); // the open fails asynchronously
    for (const r of records(255)) await w.write(r);
    const e = await failure(() => w.write(odom(255)));
    expect((e as NodeJS.ErrnoException).code).toBe('ENOENT');
    expect(e.message).toMatch(/^ENOENT: no such file or directory, open '.*\.run\.log\.\d+\.\d+\.tmp'$/);
    const c = await failure(() => w.close());
    expect(c.message).toBe(e.message);
    await w.abort();
    expect(readdirSync(dir)).toEqual([]);
  });

  it('close() reports a file that could not be created even with nothing written', async () => {
    const w = createCarmenFileWriter(join(dir, 'no-such-dir', 'x.log.gz'));
    const e = await failure(() => w.close());
    expect(e.message).toMatch(/^ENOENT: no such file or directory, open /);
  });

  it('a missing file is an error naming it; a large file is read in 1 MiB chunks', async () => {
    const missing = join(dir, 'missing.log');
    const e = await failure(() => readAll(missing));
    expect((e as NodeJS.ErrnoException).code).toBe('ENOENT');
    expect(e.message).toContain(missing);
    const big = join(dir, 'big.log');
    writeFileSync(big, '#\n'.repeat(3 << 19));
    const sizes: number[] = [];
    for await (const c of openCarmenFile(big)) sizes.push(c.length);
    expect(sizes).toEqual([1 << 20, 1 << 20, 1 << 20]);
  });
});
