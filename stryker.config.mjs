// StrykerJS for one module at a time: `npm run test:mutation -- <module…>` (stryker/run.mjs
// sets RUMBO_MUTATION_MODULE). See docs/testing.md.
import { MODULES } from './stryker/modules.mjs';

const name = process.env.RUMBO_MUTATION_MODULE ?? 'link';
const mod = MODULES[name];
if (!mod) throw new Error(`RUMBO_MUTATION_MODULE=${name}: expected one of ${Object.keys(MODULES).join(', ')}`);

/** @type {import('@stryker-mutator/api/core').PartialStrykerOptions} */
export default {
  testRunner: 'vitest',
  vitest: { configFile: 'stryker/vitest.config.ts', related: false },
  checkers: ['typescript'],
  tsconfigFile: 'tsconfig.json',
  typescriptChecker: { prioritizePerformanceOverAccuracy: true },
  mutate: mod.mutate,
  coverageAnalysis: 'perTest',
  // Static mutants (module-level constants) rerun every test for each one: hours on this suite.
  ignoreStatic: true,
  // Two cores shared by several people: one or two workers (RUMBO_MUTATION_CONCURRENCY).
  concurrency: Number(process.env.RUMBO_MUTATION_CONCURRENCY ?? 2),
  // A mutant that loops forever costs this plus a test-runner restart: keep it short.
  timeoutMS: 5_000,
  timeoutFactor: 2.5,
  incremental: true,
  // Gitignored: ~600 kB per module, rewritten by every run.
  incrementalFile: `reports/mutation/incremental-${name}.json`,
  reporters: ['clear-text', 'json', 'progress'],
  jsonReporter: { fileName: `reports/mutation/${name}.json` },
  clearTextReporter: { allowColor: false, logTests: false, maxTestsToLog: 0 },
  tempDirName: '.stryker-tmp',
  cleanTempDir: true,
  thresholds: { high: 90, low: 85, break: null },
};
