import { describe, expect, it } from 'vitest';
import { parseScene } from '../../src/io/scene/index.js';
import { getPreset } from '../../src/scene/presets.js';
import { encodeRun } from '../../src/ui/share/url-codec.js';
import { autosaveText, fitBox, initialScene, presetChoices, readSceneFile, readSettings, replayScene, sceneFile, shareHash, shareLink, MAX_SHARE_HASH_CHARS } from '../../src/ui/shell/scene-source.js';

const office = getPreset('office')!;
const seedFloor = getPreset('seed-floor')!;

describe('where the edited scene comes from', () => {
  it('a link wins over the autosave, the autosave over the seed floor', () => {
    const link = `#${shareHash(office, { slam: 'seed', planner: 'bug' })}`;
    const saved = autosaveText({ ...seedFloor, seed: 77 }, { slam: 'grid', planner: 'bug' });
    expect(initialScene(link, saved)).toEqual({ scene: office, settings: { slam: 'seed', planner: 'bug' } });
    expect(initialScene('', saved)).toEqual({ scene: { ...seedFloor, seed: 77 }, settings: { slam: 'grid', planner: 'bug' } });
    expect(initialScene('', null)).toEqual({ scene: seedFloor, settings: { slam: 'grid', planner: 'grid' } });
  });

  it('a bad link says why, and the autosave (or the default) loads instead', () => {
    const damaged = initialScene('#run=eJzLSM3JyVcozy_KSQEAGgQEXQ', null);
    expect(damaged.problem).toMatch(/^The link was not loaded: /);
    expect(damaged.scene).toEqual(seedFloor);
    const badScene = `#${encodeRun({ scene: { ...office, walls: [[0, 0, 1, 'x']] } })}`;
    const r = initialScene(badScene, autosaveText(office, { slam: 'seed', planner: 'grid' }));
    expect(r.problem).toMatch(/^The link's scene was not loaded: walls\[0\]/);
    expect(r.scene).toEqual(office);
    expect(r.settings.slam).toBe('seed');
    // A damaged autosave is cleared, with a message saying so; the default loads.
    const damagedSave = initialScene('', '{"scene": [oops');
    expect(damagedSave.scene).toEqual(seedFloor);
    expect(damagedSave.clearAutosave).toBe(true);
    expect(damagedSave.problem).toMatch(/^The autosaved scene could not be opened and was cleared: it is not valid JSON/);
    const beyond = initialScene('', autosaveText({ ...office, walls: [...office.walls, [1e18, 0, 1e18, 1]] }, { slam: 'grid', planner: 'grid' }));
    expect(beyond.clearAutosave).toBe(true);
    expect(beyond.problem).toMatch(/cleared: walls\[\d+\]\[0\]: 1000000000000000000 m is farther from the origin than rumbo takes/);
  });

  it('an autosave left mid-edit (the start on a wall) still opens: it is the user\'s work', () => {
    const midEdit = { ...office, start: { x: office.walls[0]![0], y: office.walls[0]![1], theta: 0 } };
    const r = initialScene('', autosaveText(midEdit, { slam: 'grid', planner: 'grid' }));
    expect(r.problem).toBeUndefined();
    expect(r.clearAutosave).toBeUndefined();
    expect(r.scene.start).toEqual(midEdit.start);
  });

  it('settings outside the known choices fall back to the defaults', () => {
    expect(readSettings({ slam: 'magic', planner: 'bug' })).toEqual({ slam: 'grid', planner: 'bug' });
    expect(readSettings(undefined)).toEqual({ slam: 'grid', planner: 'grid' });
  });

  it('a scene file loads with a message naming it, or says what is wrong (the first four problems)', () => {
    const ok = readSceneFile(sceneFile(office).text, 'office.json');
    expect(ok).toEqual({ ok: true, scene: office, message: `Loaded Office (${office.walls.length} walls) from office.json` });
    const bad = readSceneFile(JSON.stringify({ walls: [[0, 0, 1, 'x'], [0, 'a', 1, 1], ['b', 0, 1, 1], [0, 0, 'c', 1], [0, 0, 1, 'd'], [0, 0, 1, 'e']] }), 'broken.json');
    expect(bad.ok).toBe(false);
    expect(bad.message).toMatch(/^broken\.json was not loaded: walls\[0\]\[3\]/);
    expect(bad.message).toMatch(/\(and \d+ more\)$/);
    expect(readSceneFile('{ walls: oops', 'notjson.json').message).toMatch(/^notjson\.json was not loaded: /);
  });

  it('a scene saves under its own name made safe for a file, and reads back the same', () => {
    expect(sceneFile({ ...office, name: 'My flat (v2)!' }).name).toBe('my-flat-v2.json');
    expect(sceneFile({ ...office, name: '¿?' }).name).toBe('scene.json');
    const back = parseScene(sceneFile(office).text);
    expect(back.ok && back.scene).toEqual(office);
  });

  it('the preset picker offers every preset under its own name', () => {
    const choices = presetChoices();
    expect(choices.find((c) => c.id === 'seed-floor')).toEqual({ id: 'seed-floor', label: 'Seed floor' });
    expect(choices.length).toBeGreaterThan(2);
  });
});

describe('the box the view fits', () => {
  it('holds every wall, the start and the goal', () => {
    const b = fitBox(office, null);
    for (const w of office.walls) {
      expect(Math.min(w[0], w[2])).toBeGreaterThanOrEqual(b.minX);
      expect(Math.max(w[1], w[3])).toBeLessThanOrEqual(b.maxY);
    }
    expect(b.minX).toBeLessThanOrEqual(office.start.x);
  });

  it('gives a near-empty scene room around it, and a replayed log its whole map', () => {
    const empty = replayScene(office);
    expect(empty.walls).toEqual([]);
    expect(fitBox(empty, null)).toEqual({ minX: -2, minY: -2, maxX: 2, maxY: 2 });
    const grid = { resolution: 0.1, originX: -10, originY: -5, width: 300, height: 200, data: new Int8Array(60000) };
    expect(fitBox(empty, grid)).toEqual({ minX: -10, minY: -5, maxX: 20, maxY: 15 });
  });

});

describe('share links', () => {
  it('a link carries a drawn scene, but a scene too large for a link says so instead of making a broken one', () => {
    const ok = shareLink(office, { slam: 'grid', planner: 'grid' });
    expect(ok).toEqual({ ok: true, hash: shareHash(office, { slam: 'grid', planner: 'grid' }) });
    // An imported map's outline: thousands of short, irregular walls.
    const walls: [number, number, number, number][] = [];
    for (let i = 0; i < 3000; i++) walls.push([100 + Math.sin(i) * 20 + i * 0.013, Math.cos(i * 1.7) * 15, 100 + Math.sin(i * 0.3) * 20 + 0.05, Math.cos(i) * 15 + 0.05]);
    const big = parseScene({ ...office, walls });
    expect(big.ok).toBe(true);
    if (!big.ok) return;
    const r = shareLink(big.scene, { slam: 'grid', planner: 'grid' });
    expect(r.ok).toBe(false);
    expect(!r.ok && r.message).toMatch(/^This scene \(3000 walls\) needs a \d+ kB link, more than a link can safely carry \(8 kB\): share it as a file with Export scene instead$/);
    expect(shareHash(big.scene, { slam: 'grid', planner: 'grid' }).length).toBeGreaterThan(MAX_SHARE_HASH_CHARS);
  });
});
