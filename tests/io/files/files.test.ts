import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, writeFileSync, symlinkSync, lstatSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { AtomicFile, FileReadError, OutputBatch, readBoundedFile, writeFileAtomic } from '../../../src/io/files/node.js';

const dir = mkdtempSync(join(tmpdir(), 'rumbo-files-'));
const root = join(import.meta.dirname, '..', '..', '..');

describe('readBoundedFile', () => {
  it('reads a file within its limit, and refuses a larger one from its size alone', () => {
    const p = join(dir, 'small.json');
    writeFileSync(p, '{"a":1}');
    expect(readBoundedFile(p, 100, 'a scene file').toString()).toBe('{"a":1}');
    expect(() => readBoundedFile(p, 3, 'a scene file')).toThrow(new FileReadError(`${p}: too large for a scene file: 7 bytes (at most 3)`));
  });

  it('stops reading a device or pipe at the first byte past the limit (/dev/zero never ends)', () => {
    expect(() => readBoundedFile('/dev/zero', 1 << 20, 'a capture')).toThrow(/^\/dev\/zero: too large for a capture: more than 1048576 bytes/);
  });

  it('names a missing file, a directory', () => {
    expect(() => readBoundedFile(join(dir, 'nope'), 10, 'x')).toThrow(/nope: no such file$/);
    expect(() => readBoundedFile(dir, 10, 'x')).toThrow(/: is a directory$/);
  });
});

describe('AtomicFile and OutputBatch', () => {
  it('the target keeps its old content until commit; abort leaves it and removes the temporary', () => {
    const p = join(dir, 'out.txt');
    writeFileSync(p, 'old');
    const a = new AtomicFile(p);
    writeFileSync(a.tmpPath, 'new');
    expect(readFileSync(p, 'utf8')).toBe('old');
    a.abort();
    expect(readFileSync(p, 'utf8')).toBe('old');
    const b = new AtomicFile(p);
    writeFileSync(b.tmpPath, 'new');
    b.commit();
    expect(readFileSync(p, 'utf8')).toBe('new');
    expect(readdirSync(dir).filter((f) => f.endsWith('.tmp'))).toEqual([]);
  });

  it('writes through a symbolic link to the file it names, keeping the link', () => {
    const target = join(dir, 'real.txt');
    const link = join(dir, 'link.txt');
    writeFileSync(target, 'old');
    symlinkSync(target, link);
    writeFileAtomic(link, 'new');
    expect(lstatSync(link).isSymbolicLink()).toBe(true);
    expect(readFileSync(target, 'utf8')).toBe('new');
  });

  it('a batch puts all its files in place at commit, none before', () => {
    const sub = join(dir, 'batch');
    mkdirSync(sub);
    const batch = new OutputBatch();
    writeFileAtomic(join(sub, 'a'), 'A', batch);
    writeFileAtomic(join(sub, 'b'), 'B', batch);
    expect(readdirSync(sub).filter((f) => !f.endsWith('.tmp'))).toEqual([]);
    batch.commit();
    expect(readdirSync(sub).sort()).toEqual(['a', 'b']);
  });

  it('a process killed while writing leaves the target as it was and no temporary behind', () => {
    const p = join(dir, 'killed.txt');
    writeFileSync(p, 'precious');
    const script = `
      import { AtomicFile } from ${JSON.stringify(join(root, 'src', 'io', 'files', 'node.ts'))};
      import { writeFileSync } from 'node:fs';
      const f = new AtomicFile(${JSON.stringify(p)});
      writeFileSync(f.tmpPath, 'half');
      process.kill(process.pid, 'SIGTERM');
      setTimeout(() => f.commit(), 5000);`;
    const r = spawnSync(process.execPath, ['--import', 'tsx', '--input-type=module', '-e', script], { cwd: root, encoding: 'utf8', timeout: 30_000 });
    expect(r.status).toBe(143);
    expect(readFileSync(p, 'utf8')).toBe('precious');
    expect(readdirSync(dir).filter((f) => f.startsWith('.killed'))).toEqual([]);
  });
});
