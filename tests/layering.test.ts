/**
 * The dependency rule of docs/design.md, checked on the source: every import of src/**\/*.ts
 * (type-only ones, `export … from` and inline `import('…')` types included) must go to a
 * folder its own folder may import, and no chain of imports may come back to where it
 * started.
 */
import { readFileSync } from 'node:fs';
import { dirname, relative, resolve } from 'node:path';
import ts from 'typescript';
import { describe, expect, it } from 'vitest';
import { sourceFiles } from './source-files.js';

const SRC = resolve(__dirname, '..', 'src');

/** What each folder of src/ may import besides itself (docs/design.md "Layers"). */
const MAY_IMPORT: Record<string, readonly string[]> = {
  core: [],
  scene: ['core'],
  io: ['scene', 'core'],
  eval: ['core'],
  slam: ['core'],
  planner: ['core'],
  sim: ['scene', 'core'],
  serial: ['scene', 'core'],
  pilot: ['slam', 'planner', 'sim', 'serial', 'eval', 'io', 'scene', 'core'],
  ui: ['pilot', 'slam', 'planner', 'sim', 'serial', 'eval', 'io', 'scene', 'core'],
  cli: ['pilot', 'slam', 'planner', 'sim', 'serial', 'eval', 'io', 'scene', 'core'],
};

/** Single files allowed one edge more than their folder, and why. */
const FILE_EXCEPTIONS: Record<string, readonly string[]> = {
  // The virtual Due emulates the firmware in front of a simulated robot (tests, the demo without hardware).
  'serial/virtual-due.ts': ['sim'],
};

/** Node-only modules (they read files): only the command line may import them, so the web app never bundles node:fs. */
const NODE_ONLY = /^io\/.*(^|\/)(node|load-node)\.ts$/;

/** Every module specifier a file refers to, whatever the kind of reference. */
export function moduleSpecifiers(fileName: string, text: string): string[] {
  const sf = ts.createSourceFile(fileName, text, ts.ScriptTarget.Latest, true);
  const out: string[] = [];
  const visit = (n: ts.Node): void => {
    if ((ts.isImportDeclaration(n) || ts.isExportDeclaration(n)) && n.moduleSpecifier && ts.isStringLiteral(n.moduleSpecifier)) out.push(n.moduleSpecifier.text);
    else if (ts.isImportTypeNode(n) && ts.isLiteralTypeNode(n.argument) && ts.isStringLiteral(n.argument.literal)) out.push(n.argument.literal.text);
    else if (ts.isCallExpression(n) && n.expression.kind === ts.SyntaxKind.ImportKeyword && n.arguments[0] && ts.isStringLiteral(n.arguments[0])) out.push(n.arguments[0].text);
    else if (ts.isImportEqualsDeclaration(n) && ts.isExternalModuleReference(n.moduleReference) && ts.isStringLiteral(n.moduleReference.expression)) out.push(n.moduleReference.expression.text);
    ts.forEachChild(n, visit);
  };
  visit(sf);
  return out;
}

/** src-relative file → the src-relative files it imports. */
function importGraph(): Map<string, string[]> {
  const graph = new Map<string, string[]>();
  for (const abs of sourceFiles(SRC)) {
    const rel = relative(SRC, abs);
    const deps = moduleSpecifiers(abs, readFileSync(abs, 'utf8'))
      // Relative imports of modules (stylesheets and other assets are the bundler's business).
      .filter((s) => s.startsWith('.') && !/\.(css|svg|png|json)$/.test(s))
      .map((s) => relative(SRC, resolve(dirname(abs), s)).replace(/\.js$/, '.ts'));
    graph.set(rel, deps);
  }
  return graph;
}

const folderOf = (rel: string): string => (rel.includes('/') ? rel.slice(0, rel.indexOf('/')) : '(src)');

/** Imports that break the table above, as "from → to" lines. */
export function forbiddenEdges(graph: Map<string, string[]>): string[] {
  const bad: string[] = [];
  for (const [from, deps] of graph) {
    const f = folderOf(from);
    const allowed = new Set([f, ...(MAY_IMPORT[f] ?? []), ...(FILE_EXCEPTIONS[from] ?? [])]);
    for (const to of deps) {
      const t = folderOf(to);
      if (!graph.has(to)) bad.push(`${from} → ${to} (no such file)`);
      else if (!allowed.has(t)) bad.push(`${from} → ${to} (${f} may not import ${t})`);
      else if (NODE_ONLY.test(to) && f !== 'cli' && !NODE_ONLY.test(from)) bad.push(`${from} → ${to} (node-only module outside the command line)`);
    }
  }
  return bad;
}

/** Every import cycle (strongly connected component of more than one file, or a file importing itself). */
export function importCycles(graph: Map<string, string[]>): string[][] {
  let counter = 0;
  const index = new Map<string, number>();
  const low = new Map<string, number>();
  const stack: string[] = [];
  const onStack = new Set<string>();
  const cycles: string[][] = [];
  const connect = (v: string): void => {
    index.set(v, counter);
    low.set(v, counter);
    counter++;
    stack.push(v);
    onStack.add(v);
    for (const w of graph.get(v) ?? []) {
      if (!graph.has(w)) continue;
      if (!index.has(w)) {
        connect(w);
        low.set(v, Math.min(low.get(v)!, low.get(w)!));
      } else if (onStack.has(w)) low.set(v, Math.min(low.get(v)!, index.get(w)!));
    }
    if (low.get(v) === index.get(v)) {
      const scc: string[] = [];
      let w: string;
      do {
        w = stack.pop()!;
        onStack.delete(w);
        scc.push(w);
      } while (w !== v);
      if (scc.length > 1 || (graph.get(v) ?? []).includes(v)) cycles.push(scc.sort());
    }
  };
  for (const v of graph.keys()) if (!index.has(v)) connect(v);
  return cycles;
}

describe('the layering of src/', () => {
  const graph = importGraph();

  it('reads every kind of import, type-only and inline ones included', () => {
    const text = [
      "import { a } from './a.js';",
      "import type { B } from '../b.js';",
      "export * from './c.js';",
      "export type { D } from './d.js';",
      "let e: import('./e.js').E;",
      "const f = await import('./f.js');",
      "import './g.js';",
    ].join('\n');
    expect(moduleSpecifiers('x.ts', text)).toEqual(['./a.js', '../b.js', './c.js', './d.js', './e.js', './f.js', './g.js']);
  });

  it('finds a forbidden edge and a cycle when there is one (the check can fail)', () => {
    const g = new Map<string, string[]>([
      ['core/a.ts', ['sim/b.ts']],
      ['sim/b.ts', ['core/a.ts']],
      ['pilot/c.ts', ['io/carmen/node.ts']],
      ['io/carmen/node.ts', []],
    ]);
    expect(forbiddenEdges(g)).toEqual(['core/a.ts → sim/b.ts (core may not import sim)', 'pilot/c.ts → io/carmen/node.ts (node-only module outside the command line)']);
    expect(importCycles(g)).toEqual([['core/a.ts', 'sim/b.ts']]);
  });

  it('has every folder in the table, and the table itself is layered (no folder reaches back up)', () => {
    for (const f of new Set([...graph.keys()].map(folderOf))) expect(Object.keys(MAY_IMPORT), f).toContain(f);
    const tableGraph = new Map(Object.entries(MAY_IMPORT).map(([k, v]) => [`${k}/x.ts`, v.map((d) => `${d}/x.ts`)]));
    expect(importCycles(tableGraph)).toEqual([]);
  });

  it('imports only downwards: ui → pilot → {slam, planner, sim, serial, eval} → {scene, core}, io → scene → core', () => {
    expect(forbiddenEdges(graph)).toEqual([]);
  });

  it('has no import cycle, type-only imports included', () => {
    expect(importCycles(graph)).toEqual([]);
  });
});
