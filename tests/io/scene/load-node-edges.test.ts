import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { loadSceneArg, SceneLoadError } from '../../../src/io/scene/load-node.js';
import { MAX_SCENE_FILE_BYTES } from '../../../src/core/limits.js';

const dir = mkdtempSync(join(tmpdir(), 'rumbo-load-edges-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

/** The SceneLoadError loadSceneArg throws for `arg`. */
function failure(arg: string): SceneLoadError {
  try {
    loadSceneArg(arg);
  } catch (e) {
    if (e instanceof SceneLoadError) return e;
    throw e;
  }
  throw new Error(`expected ${arg} to be refused`);
}

const sceneFile = (name: string, v: unknown): string => {
  const f = join(dir, name);
  writeFileSync(f, JSON.stringify(v));
  return f;
};
const box = [
  [0, 0, 4, 0],
  [4, 0, 4, 4],
  [4, 4, 0, 4],
  [0, 4, 0, 0],
];

describe('loadSceneArg: the one-line message of a refused scene file', () => {
  it('shows up to 3 problems, joined by "; ", with no count when that is all', () => {
    const one = sceneFile('one.json', { walls: box, start: { x: 1, y: 1 }, goal: { x: 3, y: 3 }, seed: -1 });
    expect(failure(one).message).toBe(`${one}: seed: must be an integer in 0..4294967295`);
    const three = sceneFile('three.json', { walls: box, start: { x: 1, y: 1 }, goal: { x: 3, y: 3 }, seed: -1, name: 7, robto: {} });
    expect(failure(three).message).toBe(`${three}: robto: unknown field; name: expected a string; seed: must be an integer in 0..4294967295`);
  });

  it('after 3 problems, says how many more there are', () => {
    const four = sceneFile('four.json', { walls: box, start: { x: 1, y: 1 }, goal: { x: 3, y: 3 }, seed: -1, name: 7, robto: {}, lidr: {} });
    expect(failure(four).message).toBe(`${four}: robto: unknown field; lidr: unknown field; name: expected a string (and 1 more)`);
    const six = sceneFile('six.json', { seed: -1, name: 7, robto: {} });
    expect(failure(six).message).toBe(`${six}: robto: unknown field; name: expected a string; walls: missing (and 3 more)`);
  });

  it('is a SceneLoadError by name, so the command line prints it as one', () => {
    const e = failure(sceneFile('named.json', {}));
    expect(e.name).toBe('SceneLoadError');
    expect(e).toBeInstanceOf(Error);
  });
});

describe('loadSceneArg: files that cannot be read', () => {
  it('a missing file or a directory lists the presets it is not', () => {
    const hint = ' (and not a preset: seed-floor, office, maze)';
    const missing = join(dir, 'nope.json');
    expect(failure(missing).message).toBe(`${missing}: no such file${hint}`);
    expect(failure(dir).message).toBe(`${dir}: is a directory${hint}`);
  });

  it('a file too large is refused by its size, with no preset hint', () => {
    const big = join(dir, 'big.json');
    writeFileSync(big, Buffer.alloc(MAX_SCENE_FILE_BYTES + 1, 0x20));
    expect(failure(big).message).toBe(`${big}: too large for a scene file: ${MAX_SCENE_FILE_BYTES + 1} bytes (at most ${MAX_SCENE_FILE_BYTES})`);
  });

  it('the hint follows the error, not words in the path', () => {
    // A path through a regular file whose name happens to contain ": no such file".
    const odd = join(dir, 'x: no such file');
    writeFileSync(odd, '{}');
    const through = join(odd, 'scene.json');
    expect(failure(through).message).toBe(`${through}: a part of the path is not a directory`);
  });
});
