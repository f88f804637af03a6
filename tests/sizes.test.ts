/**
 * Size rules for the code a newcomer must read (src/ and bench/): no file over 400 lines,
 * no function over 80. Tests and e2e scenarios are exempt (a table of cases reads fine long).
 */
import { readFileSync } from 'node:fs';
import { join, relative, resolve } from 'node:path';
import ts from 'typescript';
import { describe, expect, it } from 'vitest';
import { sourceFiles } from './source-files.js';

const ROOT = resolve(__dirname, '..');
const MAX_FILE_LINES = 400;
const MAX_FUNCTION_LINES = 80;

/** "file" for a file over the line limit, "file name" for each function over its limit. */
export function oversized(fileName: string, text: string, maxFile = MAX_FILE_LINES, maxFunction = MAX_FUNCTION_LINES): string[] {
  const out: string[] = [];
  const lines = text.split('\n').length - (text.endsWith('\n') ? 1 : 0);
  if (lines > maxFile) out.push(fileName);
  const sf = ts.createSourceFile(fileName, text, ts.ScriptTarget.Latest, true);
  const visit = (n: ts.Node): void => {
    if (ts.isFunctionLike(n) && 'body' in n && n.body) {
      const first = sf.getLineAndCharacterOfPosition(n.getStart(sf)).line;
      const last = sf.getLineAndCharacterOfPosition(n.end).line;
      if (last - first + 1 > maxFunction) {
        const named = n.name ?? (ts.isVariableDeclaration(n.parent) || ts.isPropertyAssignment(n.parent) ? n.parent.name : undefined);
        out.push(`${fileName} ${named ? named.getText(sf) : `(function at line ${first + 1})`}`);
      }
    }
    ts.forEachChild(n, visit);
  };
  visit(sf);
  return out;
}

describe('size rules', () => {
  it('measure files and functions, arrow functions and methods included (the check can fail)', () => {
    const body = (n: number) => Array.from({ length: n }, (_, i) => `  x += ${i};`).join('\n');
    const text = [`function long() {\n${body(5)}\n}`, `const arrow = () => {\n${body(5)}\n};`, `class C {\n  m() {\n${body(2)}\n  }\n}`].join('\n');
    expect(oversized('f.ts', text, 10, 6)).toEqual(['f.ts', 'f.ts long', 'f.ts arrow']);
    expect(oversized('f.ts', text, 100, 7)).toEqual([]);
  });

  it(`no source file over ${MAX_FILE_LINES} lines, no function over ${MAX_FUNCTION_LINES} (src/, bench/)`, () => {
    const found: string[] = [];
    for (const dir of ['src', 'bench']) {
      for (const abs of sourceFiles(join(ROOT, dir))) found.push(...oversized(relative(ROOT, abs), readFileSync(abs, 'utf8')));
    }
    expect(found).toEqual([]);
  });
});
