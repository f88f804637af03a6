import { describe, expect, it } from 'vitest';
import { getPreset } from '../../src/scene/presets.js';
import { decodeRun, encodeRun } from '../../src/ui/share/url-codec.js';

describe('URL codec', () => {
  it('round-trips a scene and settings through the hash', () => {
    const scene = { ...getPreset('office')!, seed: 4242 };
    const hash = encodeRun({ scene, settings: { slam: 'seed', planner: 'bug' } });
    expect(hash).toMatch(/^run=[A-Za-z0-9_-]+$/);
    const r = decodeRun(`#${hash}`);
    expect(r.ok).toBe(true);
    if (r.ok !== true) return;
    expect(r.run.scene).toEqual(JSON.parse(JSON.stringify(scene)));
    expect(r.run.settings).toEqual({ slam: 'seed', planner: 'bug' });
  });

  it('compresses: a preset fits comfortably in a URL', () => {
    const scene = getPreset('seed-floor')!;
    const hash = encodeRun({ scene });
    expect(hash.length).toBeLessThan(JSON.stringify(scene).length);
  });

  it('reports no run, and damaged links with a reason', () => {
    expect(decodeRun('')).toEqual({ ok: 'none' });
    expect(decodeRun('#other=1')).toEqual({ ok: 'none' });
    const good = encodeRun({ scene: { walls: [] } });
    const cut = decodeRun(`#${good.slice(0, good.length - 6)}`);
    expect(cut.ok).toBe(false);
    if (cut.ok === false) expect(cut.error).toMatch(/damaged|JSON|scene/);
    const junk = decodeRun('#run=%%%');
    expect(junk.ok).toBe(false);
  });
});
