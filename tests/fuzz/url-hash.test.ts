/**
 * Fuzz: the address bar. Whatever follows '#' — random text, a real link with characters
 * changed or cut, zlib data that inflates without end — decodeRun answers with a run, none or
 * a one-line reason, never a throw, and never inflates more than a scene's worth.
 */
import fc from 'fast-check';
import { zlibSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { MAX_LINK_INFLATED_BYTES } from '../../src/core/limits.js';
import { getPreset } from '../../src/scene/presets.js';
import { decodeRun, encodeRun, inflateCapped } from '../../src/ui/share/url-codec.js';
import { initialScene } from '../../src/ui/shell/scene-source.js';
import { budget, isOneLine } from './budget.js';

const good = encodeRun({ scene: getPreset('seed-floor')!, settings: { slam: 'seed' } });
const b64 = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';

const mutatedLink = fc
  .tuple(fc.array(fc.tuple(fc.nat(), fc.constantFrom(...b64.split(''), '%', '=', '&', '#', '+', '/', ' ')), { maxLength: 5 }), fc.option(fc.nat()))
  .map(([edits, cut]) => {
    const c = good.split('');
    for (const [i, ch] of edits) c[5 + (i % (c.length - 5))] = ch;
    const s = c.join('');
    return cut === null ? s : s.slice(0, 5 + (cut % (s.length - 4)));
  });

function check(hash: string): void {
  const r = decodeRun(hash);
  if (r.ok === false) expect(isOneLine(r.error), r.error).toBe(true);
  // The whole path the app takes on load: never a throw, always a scene.
  const init = initialScene(hash, null);
  expect(init.scene.walls.length).toBeGreaterThanOrEqual(0);
  if (init.problem) expect(isOneLine(init.problem), init.problem).toBe(true);
}

describe('fuzz: URL hashes', () => {
  it('random, mutated and cut links: a run, none, or a one-line reason', () => {
    fc.assert(fc.property(fc.oneof(fc.string({ maxLength: 200 }), mutatedLink, fc.string({ unit: fc.constantFrom(...b64.split('')), maxLength: 300 }).map((s) => `#run=${s}`)), check), budget(600));
  });

  it('zlib data of any inflated size: decoded up to the cap, refused past it', () => {
    fc.assert(
      fc.property(fc.integer({ min: 0, max: 3 * MAX_LINK_INFLATED_BYTES }), fc.integer({ min: 0, max: 255 }), (n, byte) => {
        const data = zlibSync(new Uint8Array(n).fill(byte), { level: 9 });
        const out = inflateCapped(data, MAX_LINK_INFLATED_BYTES);
        if (n <= MAX_LINK_INFLATED_BYTES) expect(out?.length).toBe(n);
        else expect(out).toBeNull();
      }),
      budget(12),
    );
  });
});
