import { zlibSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { MAX_LINK_CHARS } from '../../src/core/limits.js';
import { contentSecurityPolicy } from '../../src/ui/csp.js';
import { gridLines } from '../../src/ui/layers/background-grid.js';
import { Autosave, AUTOSAVE_KEY } from '../../src/ui/share/autosave.js';
import { decodeRun, HASH_KEY } from '../../src/ui/share/url-codec.js';

describe('background grid lines', () => {
  it('far from the origin, where adding a step no longer moves a double, still ends', () => {
    expect(1e19 + 100 === 1e19).toBe(true);
    expect(gridLines(1e19, 1e19 + 4096, 100, 100).length).toBeLessThanOrEqual(100);
    expect(gridLines(0, 1, 0.1, 100)).toHaveLength(11);
    expect(gridLines(-Infinity, 0, 1, 100)).toEqual([]);
  });

  it('never more lines than asked for (a view too wide for its step draws none)', () => {
    expect(gridLines(-1e6, 1e6, 0.05, 200)).toEqual([]);
  });
});

describe('the link decoder bounds its work', () => {
  const link = (bytes: Uint8Array): string => `#${HASH_KEY}=${Buffer.from(zlibSync(bytes, { level: 9 })).toString('base64url')}`;

  it('a link inflating past a scene file is refused without inflating it all', () => {
    const r = decodeRun(link(new Uint8Array(64 << 20).fill(0x20)));
    expect(r).toEqual({ ok: false, error: "the link's scene inflates to more than 16777216 bytes, more than a scene may be" });
  });

  it('a link longer than the browsers keep is refused before decoding', () => {
    const r = decodeRun(`#${HASH_KEY}=${'A'.repeat(MAX_LINK_CHARS + 1)}`);
    expect(r.ok).toBe(false);
    if (r.ok === false) expect(r.error).toMatch(/characters long, more than rumbo reads \(2097152\)$/);
  });
});

/** A Storage whose every call can be made to fail, as a full or disabled one does. */
class FailingStorage implements Storage {
  data = new Map<string, string>();
  fail: Error | null = null;
  get length(): number {
    return this.data.size;
  }
  clear(): void {
    this.data.clear();
  }
  key(i: number): string | null {
    return [...this.data.keys()][i] ?? null;
  }
  getItem(k: string): string | null {
    if (this.fail) throw this.fail;
    return this.data.get(k) ?? null;
  }
  setItem(k: string, v: string): void {
    if (this.fail) throw this.fail;
    this.data.set(k, v);
  }
  removeItem(k: string): void {
    if (this.fail) throw this.fail;
    this.data.delete(k);
  }
}

describe('autosave reports storage errors', () => {
  it('the first failure is reported, repeats are not, and a success re-arms it', () => {
    const s = new FailingStorage();
    const errors: string[] = [];
    const a = new Autosave(s, (m) => errors.push(m));
    s.fail = Object.assign(new Error('quota'), { name: 'QuotaExceededError' });
    a.saveNow('one');
    a.saveNow('two');
    expect(errors).toEqual(['Autosave could not save the scene (the browser storage is full): edits are not kept across reloads; export the scene to keep it']);
    s.fail = null;
    a.saveNow('three');
    expect(s.data.get(AUTOSAVE_KEY)).toBe('three');
    s.fail = new Error('SecurityError: access denied');
    expect(a.load()).toBeNull();
    expect(errors).toHaveLength(2);
    expect(errors[1]).toMatch(/^Autosave could not read the saved scene \(SecurityError: access denied\)/);
  });
});

describe('Content-Security-Policy', () => {
  it('the build allows only its own scripts, workers and styles: no inline script, no eval, no plugin', () => {
    const p = contentSecurityPolicy(false);
    const directive = (name: string): string => p.split('; ').find((d) => d.startsWith(`${name} `)) ?? '';
    expect(directive('script-src')).toBe("script-src 'self' 'wasm-unsafe-eval'");
    expect(directive('worker-src')).toBe("worker-src 'self'");
    expect(directive('style-src')).toBe("style-src 'self'");
    expect(directive('object-src')).toBe("object-src 'none'");
    expect(p).not.toMatch(/'unsafe-inline'|'unsafe-eval'|\*|https?:/);
  });

  it('the dev server only adds inline styles (Vite injects CSS modules as <style>)', () => {
    expect(contentSecurityPolicy(true).replace(" 'unsafe-inline'", '')).toBe(contentSecurityPolicy(false));
  });
});
