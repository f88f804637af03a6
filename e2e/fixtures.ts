import { test as base, expect, type Page } from '@playwright/test';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { App } from '../src/ui/app.js';

/** The repo root (e2e/ sits in it): shared datasets are at ../shared beside it, locally and in CI. */
export const REPO_ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
export const SHARED_DIR = process.env.RUMBO_SHARED_DIR ?? resolve(REPO_ROOT, '..', 'shared');

/**
 * Every test fails on a console error or an uncaught exception in the page: the app must
 * report problems to the user, not to the console.
 */
export const test = base.extend<{ consoleErrors: string[] }>({
  consoleErrors: [
    async ({ page }, use) => {
      const errors: string[] = [];
      page.on('console', (m) => {
        if (m.type() === 'error') errors.push(m.text());
      });
      page.on('pageerror', (e) => errors.push(`uncaught: ${e.message}`));
      await use(errors);
      expect(errors, 'console errors').toEqual([]);
    },
    { auto: true },
  ],
});
export { expect };

type RumboWindow = Window & { rumbo: App };

/** Opens the app fresh (no autosave from an earlier test) and waits for the first frame. */
export async function openApp(page: Page, hash = ''): Promise<void> {
  await page.goto(`/${hash}`);
  await page.evaluate(() => localStorage.clear());
  await page.waitForFunction(() => (window as unknown as RumboWindow).rumbo !== undefined);
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText(/Ready|Paused/);
}

/** Page coordinates of a world point [m] on the 2D canvas. */
export async function worldToPage(page: Page, x: number, y: number): Promise<{ x: number; y: number }> {
  const box = await page.locator('#canvas2d').boundingBox();
  if (!box) throw new Error('no 2D canvas');
  const s = await page.evaluate(([wx, wy]) => (window as unknown as RumboWindow).rumbo.view.toScreen(wx!, wy!), [x, y]);
  return { x: box.x + s.x, y: box.y + s.y };
}

export async function clickWorld(page: Page, x: number, y: number): Promise<void> {
  const p = await worldToPage(page, x, y);
  await page.mouse.click(p.x, p.y);
}

/** Presses at one world point, drags to another, releases. */
export async function dragWorld(page: Page, a: [number, number], b: [number, number]): Promise<void> {
  const p = await worldToPage(page, a[0], a[1]);
  const q = await worldToPage(page, b[0], b[1]);
  await page.mouse.move(p.x, p.y);
  await page.mouse.down();
  await page.mouse.move((p.x + q.x) / 2, (p.y + q.y) / 2, { steps: 4 });
  await page.mouse.move(q.x, q.y, { steps: 4 });
  await page.mouse.up();
}

export async function wallCount(page: Page): Promise<number> {
  const t = (await page.getByLabel('Wall count').textContent()) ?? '';
  return Number(t.split(' ')[0]);
}

/** The current scene as the app holds it. */
export async function sceneOf(page: Page): Promise<App['doc']['scene']> {
  return page.evaluate(() => (window as unknown as RumboWindow).rumbo.doc.scene);
}

export async function metric(page: Page, label: string): Promise<string> {
  return (await page.locator(`dd[data-metric="${label}"]`).textContent()) ?? '';
}

/** Visible-pixel statistics of a PNG screenshot: distinct colours and how many pixels differ from another. */
export async function pngStats(png: Buffer): Promise<{ width: number; height: number; data: Uint8Array; colours: number }> {
  const { PNG } = await import('pngjs');
  const img = PNG.sync.read(png);
  const seen = new Set<number>();
  for (let i = 0; i < img.data.length && seen.size < 5000; i += 4 * 7) seen.add((img.data[i]! << 16) | (img.data[i + 1]! << 8) | img.data[i + 2]!);
  return { width: img.width, height: img.height, data: img.data, colours: seen.size };
}

export function differingPixels(a: Uint8Array, b: Uint8Array): number {
  let n = 0;
  for (let i = 0; i < Math.min(a.length, b.length); i += 4) {
    if (Math.abs(a[i]! - b[i]!) + Math.abs(a[i + 1]! - b[i + 1]!) + Math.abs(a[i + 2]! - b[i + 2]!) > 30) n++;
  }
  return n;
}
