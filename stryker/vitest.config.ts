// The unit-test config, narrowed to one module's tests for a mutation run (stryker/run.mjs
// sets RUMBO_MUTATION_TESTS to a comma-separated list of globs). Not merged with
// vitest.config.ts: mergeConfig would append these globs to its include, not replace it.
import { defineConfig } from 'vitest/config';
import base from '../vitest.config.js';

const include = (process.env.RUMBO_MUTATION_TESTS ?? 'tests/**/*.test.ts').split(',');
export default defineConfig({ ...base, test: { ...base.test, include } });
