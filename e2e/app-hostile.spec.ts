import { createDeflate } from 'node:zlib';
import { getPreset } from '../src/scene/presets.js';
import { AUTOSAVE_KEY } from '../src/ui/share/autosave.js';
import { encodeRun } from '../src/ui/share/url-codec.js';
import { dragWorld, expect, openApp, sceneOf, test } from './fixtures.js';

/**
 * Hostile and clumsy input to the app (issue 15): links that inflate to a gigabyte or carry a
 * wall at 1e18 m, a damaged autosave, storage that refuses to save, a file too large to be a
 * scene, an inline script. Each is refused with a message and the app keeps working. A freeze
 * would time these tests out (30 s each), so they also prove nothing blocks the tab.
 */
test.describe.configure({ timeout: 30_000 });

const seedFloor = getPreset('seed-floor')!;

/** `#run=` of zlib data that inflates to `{"scene":` plus `spaces` blanks (valid JSON, were it read). */
async function bombLink(spaces: number): Promise<string> {
  const z = createDeflate({ level: 9 });
  const parts: Buffer[] = [];
  z.on('data', (b: Buffer) => parts.push(b));
  const done = new Promise<void>((ok) => z.on('end', ok));
  z.write('{"scene":');
  const blank = Buffer.alloc(16 << 20, 0x20);
  for (let n = 0; n < spaces; n += blank.length) if (!z.write(blank)) await new Promise((ok) => z.once('drain', ok));
  z.end('{}}');
  await done;
  return `#run=${Buffer.concat(parts).toString('base64url')}`;
}

test('a 1 MB link that would inflate to a gigabyte is refused at once; the default scene opens', async ({ page }) => {
  const link = await bombLink(1 << 30);
  expect(link.length).toBeLessThan(2_000_000);
  await openApp(page, link);
  await expect(page.getByRole('alert').filter({ hasText: /^The link was not loaded: the link's scene inflates to more than 16777216 bytes/ })).toBeVisible();
  expect((await sceneOf(page)).name).toBe(seedFloor.name);
});

test('a link with a wall at x = 1e18 is refused and the tab stays responsive', async ({ page }) => {
  const link = `#${encodeRun({ scene: { ...seedFloor, walls: [...seedFloor.walls, [1e18, 0, 1e18, 1]] } })}`;
  await openApp(page, link);
  await expect(page.getByRole('alert').filter({ hasText: /^The link's scene was not loaded: walls\[\d+\]\[0\]: 1000000000000000000 m is farther from the origin than rumbo takes/ })).toBeVisible();
  // Still drawing and editing: a wall drawn now is there.
  const before = (await sceneOf(page)).walls.length;
  await page.getByRole('button', { name: 'Draw walls' }).click();
  await dragWorld(page, [1, 1], [2, 1]);
  expect((await sceneOf(page)).walls.length).toBe(before + 1);
});

test('a damaged autosave is cleared with a message, and the next edit is saved again', async ({ page }) => {
  await openApp(page);
  await page.evaluate((key) => localStorage.setItem(key, '{"scene": [oops'), AUTOSAVE_KEY);
  await page.reload();
  await expect(page.getByRole('alert').filter({ hasText: /^The autosaved scene could not be opened and was cleared: it is not valid JSON/ })).toBeVisible();
  expect(await page.evaluate((key) => localStorage.getItem(key), AUTOSAVE_KEY)).toBeNull();
  await page.getByRole('button', { name: 'Draw walls' }).click();
  await dragWorld(page, [1, 1], [2, 1]);
  await expect.poll(() => page.evaluate((key) => localStorage.getItem(key) !== null, AUTOSAVE_KEY)).toBe(true);
});

test('storage that refuses to save is reported once, and editing goes on', async ({ page }) => {
  await page.addInitScript(() => {
    Storage.prototype.setItem = () => {
      throw new DOMException('quota', 'QuotaExceededError');
    };
  });
  await openApp(page);
  await page.getByRole('button', { name: 'Draw walls' }).click();
  await dragWorld(page, [1, 1], [2, 1]);
  await dragWorld(page, [1, 2], [2, 2]);
  const warning = page.getByRole('status').filter({ hasText: /^Autosave could not save the scene \(the browser storage is full\)/ });
  await expect(warning).toHaveCount(1);
});

test('a file too large to be a scene is refused before it is read', async ({ page }) => {
  await openApp(page);
  const before = await sceneOf(page);
  await page.getByLabel('Import scene').setInputFiles({ name: 'big.json', mimeType: 'application/json', buffer: Buffer.alloc(17_000_000, 0x20) });
  await expect(page.getByRole('status').filter({ hasText: /^big\.json: 17\.0 MB is too large for a scene file \(at most 16\.8 MB\)$/ })).toBeVisible();
  expect(await sceneOf(page)).toEqual(before);
});

test('the Content-Security-Policy blocks an inline script', async ({ page, consoleErrors }) => {
  await openApp(page);
  const policy = await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content');
  expect(policy).toContain("script-src 'self' 'wasm-unsafe-eval'");
  const ran = await page.evaluate(async () => {
    const seen = new Promise<string>((ok) => document.addEventListener('securitypolicyviolation', (e) => ok(e.effectiveDirective), { once: true }));
    const s = document.createElement('script');
    s.textContent = 'window.__inlineRan = true';
    document.head.append(s);
    return { ran: (window as unknown as { __inlineRan?: boolean }).__inlineRan === true, directive: await seen };
  });
  expect(ran).toEqual({ ran: false, directive: 'script-src-elem' });
  // The browser logs the refusal as a console error: that one is expected here.
  const i = consoleErrors.findIndex((e) => /Content Security Policy/.test(e));
  expect(i).toBeGreaterThanOrEqual(0);
  consoleErrors.splice(i, 1);
});
