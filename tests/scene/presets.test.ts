import { describe, expect, it } from 'vitest';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { getPreset, PRESET_NAMES } from '../../src/scene/presets.js';
import { loadSceneArg, SceneLoadError } from '../../src/io/scene/load-node.js';
import { parseScene, serializeScene } from '../../src/io/scene/parse.js';
import { mazeWalls } from '../../src/scene/maze.js';
import { World } from '../../src/sim/world.js';
import { isReachable } from '../../src/sim/reachable.js';

describe('presets', () => {
  it('are seed-floor, office and maze, each a valid scene that survives a round trip', () => {
    expect([...PRESET_NAMES]).toEqual(['seed-floor', 'office', 'maze']);
    for (const name of PRESET_NAMES) {
      const s = getPreset(name)!;
      expect(parseScene(serializeScene(s))).toEqual({ ok: true, scene: s });
    }
    expect(getPreset('nope')).toBeUndefined();
    expect(getPreset('toString')).toBeUndefined();
  });

  it('hand out fresh copies', () => {
    const a = getPreset('seed-floor')!;
    a.walls.pop();
    expect(getPreset('seed-floor')!.walls.length).toBe(a.walls.length + 1);
  });

  it.each([...PRESET_NAMES])('%s: the goal is reachable through doors at least 0.6 m wide', (name) => {
    const s = getPreset(name)!;
    const world = new World(s.walls);
    // A 0.58 m disc still gets through every door on the way: doors are ≥ 0.6 m.
    expect(isReachable(world, s.start, s.goal, 0.29)).toBe(true);
  });

  it.each([...PRESET_NAMES])('%s: the floor is closed (nothing leaks to the outside)', (name) => {
    const s = getPreset(name)!;
    const world = new World(s.walls);
    let maxX = -Infinity;
    for (const w of s.walls) maxX = Math.max(maxX, w[0], w[2]);
    expect(isReachable(world, s.start, { x: maxX + 0.5, y: s.start.y }, 0.02, { resolution: 0.02 })).toBe(false);
    for (const r of s.rooms ?? []) expect(isReachable(world, r, { x: maxX + 0.5, y: r.y }, 0.02, { resolution: 0.02 })).toBe(false);
  });

  it('seed-floor: three rooms named 1–3 and a corridor; start in room 2, goal in room 1 (thesis fig. 37)', () => {
    const s = getPreset('seed-floor')!;
    const names = (s.rooms ?? []).map((r) => r.name);
    expect(names).toEqual(expect.arrayContaining(['1', '2', '3', 'corridor']));
    const world = new World(s.walls);
    const room = (n: string) => s.rooms!.find((r) => r.name === n)!;
    // Rooms are separate spaces: a 1 m disc (wider than any 0.9 m door) cannot go from one to another.
    const sealed = (a: { x: number; y: number }, b: { x: number; y: number }) => !isReachable(world, a, b, 0.5);
    expect(sealed(room('1'), room('2'))).toBe(true);
    expect(sealed(room('2'), room('3'))).toBe(true);
    expect(sealed(room('1'), room('corridor'))).toBe(true);
    expect(isReachable(world, s.start, room('2'), 0.4)).toBe(true); // start is in room 2
    expect(isReachable(world, s.goal, room('1'), 0.4)).toBe(true); // goal is in room 1
  });

  it('maze: a perfect maze, deterministic for a seed', () => {
    const a = mazeWalls({ cols: 6, rows: 5, cell: 1, seed: 3 });
    expect(mazeWalls({ cols: 6, rows: 5, cell: 1, seed: 3 })).toEqual(a);
    expect(mazeWalls({ cols: 6, rows: 5, cell: 1, seed: 4 })).not.toEqual(a);
    // A perfect maze on c×r cells removes exactly c·r − 1 walls between cells: count unit pieces.
    let unit = 0;
    for (const [x1, y1, x2, y2] of a) unit += Math.round(Math.abs(x2 - x1) + Math.abs(y2 - y1));
    const full = 6 * (5 + 1) + 5 * (6 + 1);
    expect(unit).toBe(full - (6 * 5 - 1));
    const world = new World(a);
    for (let i = 0; i < 6; i++) for (let j = 0; j < 5; j++) expect(isReachable(world, { x: 0.5, y: 0.5 }, { x: i + 0.5, y: j + 0.5 }, 0.3)).toBe(true);
  });
});

describe('loadSceneArg', () => {
  const dir = mkdtempSync(join(tmpdir(), 'rumbo-scene-'));

  it('loads presets by name and files by path', () => {
    expect(loadSceneArg('office').scene.name).toBe('Office');
    const f = join(dir, 'ok.json');
    writeFileSync(f, serializeScene(getPreset('maze')!));
    expect(loadSceneArg(f).scene).toEqual(getPreset('maze'));
  });

  it('names the file and says what is wrong, in one line', () => {
    const f = join(dir, 'bad.json');
    writeFileSync(f, JSON.stringify({ walls: [[0, 0, 1, 'x']], start: { x: 5, y: 5 }, goal: { x: 1, y: 1 } }));
    expect(() => loadSceneArg(f)).toThrow(SceneLoadError);
    expect(() => loadSceneArg(f)).toThrow(`${f}: walls[0][3]: expected a number`);
    expect(() => loadSceneArg(join(dir, 'missing.json'))).toThrow(/missing\.json: no such file \(and not a preset: seed-floor, office, maze\)/);
    const g = join(dir, 'syntax.json');
    writeFileSync(g, '{\n "walls": [\n');
    expect(() => loadSceneArg(g)).toThrow(new RegExp(`^${g.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}: JSON syntax error at line 3`));
  });
});
