#!/usr/bin/env node
// `npm run test:mutation -- [module…]`: StrykerJS over each named module in turn (default: all,
// smallest first), then one line per module with its mutation score. See docs/testing.md.
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { MODULES } from './modules.mjs';

const ORDER = ['link', 'xv11', 'scene', 'carmen', 'planner', 'grid-predict-match', 'pilot'];
const args = process.argv.slice(2);
const names = args.length ? args : ORDER;
for (const n of names) if (!MODULES[n]) throw new Error(`unknown module '${n}': expected one of ${ORDER.join(', ')}`);

// Stryker runs the tests in a sandbox under .stryker-tmp/, where ../shared is not the shared folder.
const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const shared = process.env.RUMBO_SHARED_DIR ?? resolve(repo, '..', 'shared');

const summary = [];
for (const name of names) {
  const env = { ...process.env, RUMBO_SHARED_DIR: shared, RUMBO_MUTATION_MODULE: name, RUMBO_MUTATION_TESTS: MODULES[name].tests.join(',') };
  const r = spawnSync(process.execPath, ['node_modules/@stryker-mutator/core/bin/stryker.js', 'run', 'stryker.config.mjs'], { stdio: 'inherit', env });
  if (r.status !== 0) {
    summary.push(`${name}: stryker exited ${r.status}`);
    continue;
  }
  summary.push(`${name}: ${score(`reports/mutation/${name}.json`)}`);
}
process.stdout.write(`\nmutation scores\n${summary.map((s) => `  ${s}`).join('\n')}\n`);

/** Killed + timed out over valid mutants (no coverage counts as survived), as Stryker scores it. */
function score(file) {
  if (!existsSync(file)) return 'no report';
  const report = JSON.parse(readFileSync(file, 'utf8'));
  const count = {};
  for (const f of Object.values(report.files)) for (const m of f.mutants) count[m.status] = (count[m.status] ?? 0) + 1;
  const detected = (count.Killed ?? 0) + (count.Timeout ?? 0);
  const undetected = (count.Survived ?? 0) + (count.NoCoverage ?? 0);
  const pct = detected + undetected ? (100 * detected) / (detected + undetected) : NaN;
  return `${pct.toFixed(1)} % (${detected} killed, ${count.Survived ?? 0} survived, ${count.NoCoverage ?? 0} no coverage, ${count.CompileError ?? 0} type errors, ${count.Ignored ?? 0} ignored)`;
}
