/**
 * docs/limits.md states every limit of src/core/limits.ts (and the map format's and the
 * work budgets') with its value: change a number in the code and this fails until the page
 * says the same.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import * as limits from '../src/core/limits.js';
import * as map from '../src/io/map/map-server.js';
import * as shortest from '../src/pilot/shortest.js';
import * as index from '../src/sim/wall-index.js';
import * as planning from '../src/planner/planning-grid.js';

const page = readFileSync(join(import.meta.dirname, '..', 'docs', 'limits.md'), 'utf8');
const rows = page.split('\n').filter((l) => l.startsWith('| '));

/** The words a value is written in on the page. */
function shown(v: unknown): string[] {
  if (typeof v === 'number') return [String(v)];
  const r = v as { min?: number; max?: number };
  if (typeof r.min === 'number' && typeof r.max === 'number') return [`${r.min}..${r.max}`];
  return Object.entries(v as Record<string, { min: number; max: number }>).map(([k, x]) => `\`${k}\` ${x.min}..${x.max}`);
}

const documented: [string, Record<string, unknown>, string[]][] = [
  ['src/core/limits.ts', limits, Object.keys(limits).filter((k) => /^[A-Z_]+$/.test(k))],
  ['src/io/map/map-server.ts', map, ['MAX_MAP_YAML_BYTES', 'MAX_PGM_PIXELS', 'MAX_PGM_SIDE', 'MAX_PGM_BYTES']],
  ['src/pilot/shortest.ts', shortest, ['MAX_SHORTEST_CELLS', 'MAX_SHORTEST_RESOLUTION']],
  ['src/sim/wall-index.ts', index, ['CELLS_PER_WALL', 'REGISTRATIONS_PER_WALL']],
  ['src/planner/planning-grid.ts', planning, ['MAX_PLANNING_CELLS', 'BEYOND_MAP_M']],
];

describe('docs/limits.md', () => {
  it.each(documented)('lists every limit of %s with its value', (_file, mod, names) => {
    expect(names.length).toBeGreaterThan(0);
    for (const name of names) {
      const row = rows.find((r) => r.includes(`\`${name}\``));
      expect(row, `${name} has no row`).toBeDefined();
      const sameRow = rows.filter((r) => r.includes(`\`${name}\``)).join(' ');
      for (const w of shown(mod[name])) expect(sameRow, `${name} = ${w}`).toContain(w);
    }
  });

  it('is linked from the README', () => {
    expect(readFileSync(join(import.meta.dirname, '..', 'README.md'), 'utf8')).toContain('docs/limits.md');
  });
});
