// The unit-test config, narrowed to one module's tests for a mutation run (stryker/run.mjs
// sets RUMBO_MUTATION_TESTS to a comma-separated list of globs).
import { defineConfig, mergeConfig } from 'vitest/config';
import base from '../vitest.config.js';

const include = (process.env.RUMBO_MUTATION_TESTS ?? 'tests/**/*.test.ts').split(',');
export default mergeConfig(base, defineConfig({ test: { include } }), false);
