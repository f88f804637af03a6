#!/usr/bin/env node
/**
 * Mutation testing for the firmware core (docs/testing.md): plants one small bug at a time in
 * arduino/rumbo_due/src/rumbo/*.cpp — the classes StrykerJS uses on the TypeScript side:
 * relational boundary (< ↔ <=, > ↔ >=), negated conditions (== ↔ !=), logical (&& ↔ ||),
 * arithmetic (+ ↔ -), increments (++ ↔ --), boolean literals, and the 0 / 1 literals — rebuilds
 * the host tests (`make -C arduino test`'s sources, the mutated file recompiled alone) and runs
 * them. A mutant is killed when the tests fail or the run crashes or hangs; one that does not
 * compile is not counted. Prints every survivor and the score per file.
 *   node arduino/tools/mutate.mjs [file.cpp …]      (from the repository root)
 * The sources are never touched: each mutant is written to arduino/build/mutate/ and compiled
 * from there with the core's folder on the include path, so a commit meanwhile is safe.
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdirSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { basename, dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const ARDUINO = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const CORE = join(ARDUINO, 'rumbo_due', 'src', 'rumbo');
const BUILD = join(ARDUINO, 'build', 'mutate');
const CXX = process.env.CXX ?? 'g++';
const FLAGS = ['-std=c++17', '-O1', '-w'];
const RUN_TIMEOUT_MS = 20_000;

/** Operator swaps, applied one occurrence at a time. Lookarounds keep <<, ->, <= etc. whole. */
const SWAPS = [
  { name: 'boundary', re: /(?<![<>=!-])<(?![<=])/g, to: '<=' },
  { name: 'boundary', re: /(?<![<>=!-])<=/g, to: '<' },
  { name: 'boundary', re: /(?<![<>=-])>(?![>=])/g, to: '>=' },
  { name: 'boundary', re: /(?<![<>=!-])>=/g, to: '>' },
  { name: 'negation', re: /==/g, to: '!=' },
  { name: 'negation', re: /!=/g, to: '==' },
  { name: 'logical', re: /&&/g, to: '||' },
  { name: 'logical', re: /\|\|/g, to: '&&' },
  { name: 'arithmetic', re: /(?<=[\w)\]] )\+(?= [\w(])/g, to: '-' },
  { name: 'arithmetic', re: /(?<=[\w)\]] )-(?= [\w(])/g, to: '+' },
  { name: 'increment', re: /\+\+/g, to: '--' },
  { name: 'increment', re: /(?<!-)--(?!-)/g, to: '++' },
  { name: 'literal', re: /\btrue\b/g, to: 'false' },
  { name: 'literal', re: /\bfalse\b/g, to: 'true' },
  { name: 'literal', re: /(?<![\w.])0(?![\w.])/g, to: '1' },
  { name: 'literal', re: /(?<![\w.])1(?![\w.])/g, to: '0' },
];

function mutantsOf(text) {
  const lines = text.split('\n');
  const out = [];
  let inBlock = false;
  lines.forEach((line, i) => {
    const t = line.trim();
    if (inBlock) {
      if (t.includes('*/')) inBlock = false;
      return;
    }
    if (t.startsWith('/*')) {
      inBlock = !t.includes('*/');
      return;
    }
    if (t.startsWith('#') || t.startsWith('//') || t === '') return;
    // Code only: not the trailing comment, not string literals.
    const cut = line.indexOf('//');
    const code = cut >= 0 ? line.slice(0, cut) : line;
    const masked = code.replace(/"(?:[^"\\]|\\.)*"|'(?:[^'\\]|\\.)*'/g, (s) => ' '.repeat(s.length));
    for (const s of SWAPS) {
      for (const m of masked.matchAll(s.re)) {
        const at = m.index;
        const mutated = line.slice(0, at) + s.to + line.slice(at + m[0].length);
        out.push({ line: i, kind: s.name, from: m[0], to: s.to, text: mutated });
      }
    }
  });
  return out;
}

function sources() {
  const core = readdirSync(CORE).filter((f) => f.endsWith('.cpp')).map((f) => join(CORE, f));
  const tests = readdirSync(join(ARDUINO, 'tests')).filter((f) => f.endsWith('.cpp')).map((f) => join(ARDUINO, 'tests', f));
  return [...core, join(ARDUINO, 'virtual', 'virtual_board.cpp'), ...tests];
}

const obj = (src) => join(BUILD, basename(src).replace(/\.cpp$/, '.o'));

function compile(src, out, include = []) {
  const r = spawnSync(CXX, [...FLAGS, ...include.map((d) => `-I${d}`), '-c', src, '-o', out], { encoding: 'utf8' });
  return r.status === 0;
}

function linkAndRun(objs) {
  const exe = join(BUILD, 'host_tests');
  execFileSync(CXX, ['-o', exe, ...objs]);
  const r = spawnSync(exe, [], { cwd: ARDUINO, encoding: 'utf8', timeout: RUN_TIMEOUT_MS });
  return r.status === 0 && !r.signal;
}

mkdirSync(BUILD, { recursive: true });
const all = sources();
for (const s of all) if (!compile(s, obj(s))) throw new Error(`${s}: does not compile unmutated`);
if (!linkAndRun(all.map(obj))) throw new Error('the host tests fail without any mutant');

const wanted = process.argv.slice(2);
const targets = all.filter((s) => s.startsWith(CORE) && (wanted.length === 0 || wanted.includes(basename(s))));
const results = [];
for (const file of targets) {
  const original = readFileSync(file, 'utf8');
  const lines = original.split('\n');
  const per = { file: basename(file), killed: 0, survived: [], invalid: 0 };
  const copy = join(BUILD, `mutant-${basename(file)}`);
  const mobj = join(BUILD, 'mutant.o');
  for (const m of mutantsOf(original)) {
    const mutated = [...lines];
    mutated[m.line] = m.text;
    writeFileSync(copy, mutated.join('\n'));
    if (!compile(copy, mobj, [CORE])) per.invalid++;
    else if (linkAndRun(all.map((s) => (s === file ? mobj : obj(s))))) per.survived.push(`${per.file}:${m.line + 1} ${m.kind} ${m.from} → ${m.to}: ${m.text.trim()}`);
    else per.killed++;
  }
  results.push(per);
}
let killed = 0;
let total = 0;
for (const r of results) {
  const n = r.killed + r.survived.length;
  killed += r.killed;
  total += n;
  process.stdout.write(`${r.file}: ${n ? ((100 * r.killed) / n).toFixed(1) : '—'} % (${r.killed}/${n} killed, ${r.invalid} did not compile)\n`);
  for (const s of r.survived) process.stdout.write(`  survived ${s}\n`);
}
process.stdout.write(`firmware core: ${total ? ((100 * killed) / total).toFixed(1) : '—'} % (${killed}/${total} killed)\n`);
