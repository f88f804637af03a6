import { describe, expect, it } from 'vitest';
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { datasetPath, REPO_ROOT, requireShared, sharedDir } from '../bench/lib/shared-data.js';

function files(dir: string): string[] {
  return readdirSync(dir).flatMap((f) => {
    const p = join(dir, f);
    return statSync(p).isDirectory() ? files(p) : /\.(ts|js|mjs)$/.test(f) ? [p] : [];
  });
}

describe('shared data through one helper', () => {
  it('is ../shared next to the repository, or RUMBO_SHARED_DIR (relative to the repository)', () => {
    expect(REPO_ROOT).toBe(resolve(import.meta.dirname, '..'));
    expect(sharedDir({})).toBe(resolve(REPO_ROOT, '..', 'shared'));
    expect(sharedDir({ RUMBO_SHARED_DIR: '/data/rumbo' })).toBe('/data/rumbo');
    expect(sharedDir({ RUMBO_SHARED_DIR: 'fixtures/shared' })).toBe(join(REPO_ROOT, 'fixtures', 'shared'));
    expect(datasetPath('aces-corrected.log.gz', { RUMBO_SHARED_DIR: '/d' })).toBe('/d/datasets/aces-corrected.log.gz');
    expect(() => requireShared('/nonexistent/rumbo/x.log')).toThrow(/^\/nonexistent\/rumbo\/x\.log: shared data not found \(.*RUMBO_SHARED_DIR\)$/);
    expect(existsSync(datasetPath('aces-corrected.log.gz'))).toBe(true);
  });
  it('no test, benchmark or source file names the shared folder by an absolute path', () => {
    const offenders: string[] = [];
    for (const dir of ['src', 'tests', 'bench', 'e2e'])
      for (const f of files(join(REPO_ROOT, dir))) {
        const text = readFileSync(f, 'utf8');
        // Built from parts so this file does not match itself.
        if (text.includes(['', 'work', 'shared'].join('/'))) offenders.push(f);
      }
    expect(offenders).toEqual([]);
  });
});
