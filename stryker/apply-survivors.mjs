#!/usr/bin/env node
// `node stryker/apply-survivors.mjs REPORT.json TEST_FILE…`: applies each mutant that a Stryker
// report lists as Survived or NoCoverage, one at a time, to a scratch copy of the repository
// (src, tests, configs; node_modules linked) and runs the given test files against it. Prints
// each mutant as KILLED (a test failed) or SURVIVED, then the counts. How the "by hand" rows of
// docs/testing.md were measured: a file's new tests against its earlier run's survivors, in
// minutes rather than a Stryker rerun of every mission test.
import { spawnSync } from 'node:child_process';
import { cpSync, mkdtempSync, readFileSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const [report, ...tests] = process.argv.slice(2);
if (!report || tests.length === 0) {
  process.stderr.write('usage: node stryker/apply-survivors.mjs REPORT.json TEST_FILE…\n');
  process.exit(2);
}
const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const box = mkdtempSync(join(tmpdir(), 'rumbo-mutants-'));
for (const f of ['src', 'tests', 'package.json', 'tsconfig.json', 'vitest.config.ts']) cpSync(join(repo, f), join(box, f), { recursive: true });
symlinkSync(join(repo, 'node_modules'), join(box, 'node_modules'));
const env = { ...process.env, RUMBO_SHARED_DIR: process.env.RUMBO_SHARED_DIR ?? resolve(repo, '..', 'shared') };

let killed = 0;
let survived = 0;
try {
  const files = JSON.parse(readFileSync(report, 'utf8')).files;
  for (const [file, entry] of Object.entries(files)) {
    const path = join(box, file);
    const original = readFileSync(path, 'utf8');
    // Stryker's locations are 1-based lines and columns.
    const lineStart = [0];
    for (const line of original.split('\n')) lineStart.push(lineStart[lineStart.length - 1] + line.length + 1);
    const offset = (p) => lineStart[p.line - 1] + p.column - 1;
    for (const m of entry.mutants) {
      if (m.status !== 'Survived' && m.status !== 'NoCoverage') continue;
      writeFileSync(path, original.slice(0, offset(m.location.start)) + m.replacement + original.slice(offset(m.location.end)));
      const r = spawnSync(process.execPath, [join(repo, 'node_modules/vitest/vitest.mjs'), 'run', ...tests], { cwd: box, env, encoding: 'utf8', timeout: 120_000 });
      const dead = r.status !== 0;
      if (dead) killed++;
      else survived++;
      process.stdout.write(`${dead ? 'KILLED  ' : 'SURVIVED'} ${file}:${m.location.start.line}:${m.location.start.column} ${m.mutatorName} ${JSON.stringify(m.replacement)}\n`);
    }
    writeFileSync(path, original);
  }
} finally {
  rmSync(box, { recursive: true, force: true });
}
process.stdout.write(`killed ${killed}, survived ${survived}\n`);
