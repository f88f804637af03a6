import { linkSync, mkdirSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { checkOutputs } from '../../src/cli/output.js';

const dir = mkdtempSync(join(tmpdir(), 'rumbo-out-'));
const input = join(dir, 'in.log');
writeFileSync(input, 'x');
mkdirSync(join(dir, 'results'));

const refused = (outputs: { option: string; path: string }[], inputs = [{ option: '--in', path: input }]): string => {
  try {
    checkOutputs(outputs, inputs);
  } catch (e) {
    return (e as Error).message;
  }
  return 'accepted';
};

describe('checkOutputs: every output is refused before any work when it cannot be written or would overwrite an input', () => {
  it('accepts a new file in an existing directory, and an existing file that is no input', () => {
    expect(refused([{ option: '--out', path: join(dir, 'new.log') }])).toBe('accepted');
    writeFileSync(join(dir, 'old.log'), 'y');
    expect(refused([{ option: '--out', path: join(dir, 'old.log') }])).toBe('accepted');
  });

  it('refuses a directory, with or without the slash', () => {
    expect(refused([{ option: '--out', path: join(dir, 'results') }])).toBe(`--out ${join(dir, 'results')}: is a directory; give a file name inside it`);
    expect(refused([{ option: '--log', path: 'results/' }])).toBe('--log results/: is a directory; give a file name inside it');
  });

  it('refuses a file in a directory that does not exist', () => {
    expect(refused([{ option: '--map', path: join(dir, 'nowhere', 'm.yaml') }])).toBe(`--map ${join(dir, 'nowhere', 'm.yaml')}: the directory ${join(dir, 'nowhere')} does not exist`);
  });

  it('refuses an output that is an input: the same name, another spelling, a hard link', () => {
    expect(refused([{ option: '--out', path: input }])).toMatch(/is the same file as --in .*in\.log: rumbo never writes over its input; give another name$/);
    expect(refused([{ option: '--out', path: join(dir, 'results', '..', 'in.log') }])).toMatch(/is the same file as --in/);
    linkSync(input, join(dir, 'hard.log'));
    expect(refused([{ option: '--out', path: join(dir, 'hard.log') }])).toMatch(/is the same file as --in/);
  });

  it('refuses two outputs that are one file', () => {
    const p = join(dir, 'twice.json');
    expect(refused([{ option: '--out', path: p }, { option: '--log', path: p }], [])).toBe(`--log ${p} is the same file as --out ${p}; give each output its own name`);
  });
});
