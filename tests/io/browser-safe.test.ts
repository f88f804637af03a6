import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { builtinModules } from 'node:module';
import { dirname, join, resolve } from 'node:path';

/**
 * The interop readers and writers are meant for the app too (a browser, a Web Worker): no
 * module they import, directly or through other rumbo modules, may be a Node built-in.
 * The Node adapters (node.ts) are the only place file access lives.
 */
const root = join(import.meta.dirname, '..', '..');
const NODE = new Set([...builtinModules, ...builtinModules.map((m) => `node:${m}`)]);

function importsOf(file: string): string[] {
  const text = readFileSync(file, 'utf8');
  return [...text.matchAll(/^\s*(?:import|export)\s[^'"]*?from\s+['"]([^'"]+)['"]/gm), ...text.matchAll(/import\(\s*['"]([^'"]+)['"]\s*\)/g)].map((m) => m[1]!);
}

function closure(entry: string): { files: string[]; external: string[] } {
  const seen = new Set<string>();
  const external = new Set<string>();
  const todo = [resolve(root, entry)];
  while (todo.length) {
    const f = todo.pop()!;
    if (seen.has(f)) continue;
    seen.add(f);
    for (const spec of importsOf(f)) {
      if (spec.startsWith('.')) todo.push(resolve(dirname(f), spec.replace(/\.js$/, '.ts')));
      else external.add(spec);
    }
  }
  return { files: [...seen], external: [...external] };
}

describe('interop modules are browser-safe', () => {
  it.each(['src/io/tum/index.ts', 'src/io/mcap/index.ts', 'src/io/map/map-server.ts', 'src/io/map/scene-from-map.ts'])('%s imports no Node built-in', (entry) => {
    const { files, external } = closure(entry);
    expect(files.length).toBeGreaterThan(0);
    expect(external.filter((m) => NODE.has(m))).toEqual([]);
    expect(files.filter((f) => f.endsWith('node.ts'))).toEqual([]);
  });
});
