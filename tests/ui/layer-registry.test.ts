import { describe, expect, it } from 'vitest';
import { LayerRegistry } from '../../src/ui/layers/registry.js';
import { createLayerRegistry } from '../../src/ui/layers/index.js';

describe('LayerRegistry', () => {
  const mk = (id: string, on: boolean) => ({ id, label: id, defaultOn: on, draw: () => undefined });

  it('toggles layers and keeps draw order', () => {
    const r = new LayerRegistry<void>();
    r.register(mk('a', true));
    r.register(mk('b', false));
    r.register(mk('c', true));
    expect(r.visible().map((l) => l.id)).toEqual(['a', 'c']);
    const seen: [string, boolean][] = [];
    r.onChange((id, on) => seen.push([id, on]));
    r.toggle('b');
    r.set('a', false);
    r.set('a', false);
    expect(r.visible().map((l) => l.id)).toEqual(['b', 'c']);
    expect(seen).toEqual([
      ['b', true],
      ['a', false],
    ]);
  });

  it('rejects duplicates and unknown ids, restores saved state', () => {
    const r = new LayerRegistry<void>();
    r.register(mk('a', true));
    expect(() => r.register(mk('a', false))).toThrow(/twice/);
    expect(() => r.set('zz', true)).toThrow(/no layer/);
    r.restore({ a: false, gone: true });
    expect(r.snapshot()).toEqual({ a: false });
  });

  it('the app registers one layer per view of the issue', () => {
    const ids = createLayerRegistry().list().map((l) => l.id);
    for (const id of ['walls', 'rays', 'points', 'clusters', 'segments', 'line-map', 'occupancy', 'path', 'traj-truth', 'traj-odom', 'traj-est', 'robot']) {
      expect(ids).toContain(id);
    }
  });
});
