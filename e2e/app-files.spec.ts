import { readFile } from 'node:fs/promises';
import { dragWorld, expect, openApp, sceneOf, test, wallCount } from './fixtures.js';

test('load a preset from the picker', async ({ page }) => {
  await openApp(page);
  await page.getByLabel('Preset').selectOption({ label: 'Office' });
  await page.getByRole('button', { name: 'Load preset' }).click();
  const s = await sceneOf(page);
  expect(s.name).toMatch(/office/i);
  expect(await wallCount(page)).toBe(s.walls.length);
  expect(s.walls.length).toBeGreaterThan(20);
  // Loading a preset is itself undoable.
  await page.keyboard.press('Control+z');
  expect((await sceneOf(page)).name).toMatch(/seed/i);
});

test('export a scene, change it, import the file back: the same scene returns', async ({ page }, info) => {
  await openApp(page);
  await page.getByRole('button', { name: 'Draw walls' }).click();
  await dragWorld(page, [1, 1], [2.5, 1]);
  await page.getByLabel('Seed').fill('99');
  await page.getByLabel('Seed').press('Enter');
  const original = await sceneOf(page);

  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Export scene' }).click()]);
  const path = info.outputPath(download.suggestedFilename());
  await download.saveAs(path);
  const text = await readFile(path, 'utf8');
  expect(JSON.parse(text)).toMatchObject({ format: 'rumbo-scene', version: 1, seed: 99 });

  await page.getByRole('button', { name: 'Clear walls' }).click();
  await page.getByLabel('Seed').fill('5');
  await page.getByLabel('Seed').press('Enter');
  expect(await wallCount(page)).toBe(0);

  await page.getByLabel('Import scene').setInputFiles(path);
  await expect(page.getByRole('status').filter({ hasText: /^Loaded/ })).toBeVisible();
  expect(await sceneOf(page)).toEqual(original);
  await expect(page.getByLabel('Seed')).toHaveValue('99');
});

test('a bad scene file says why and leaves the current scene alone', async ({ page }) => {
  await openApp(page);
  const before = await sceneOf(page);
  const bad = JSON.stringify({ format: 'rumbo-scene', version: 1, walls: [[0, 0, 1, 'x']], start: { x: 0.5, y: 0.5 }, goal: { x: 3, y: 3 } });
  await page.getByLabel('Import scene').setInputFiles({ name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from(bad) });
  const alert = page.getByRole('alert');
  await expect(alert).toContainText('broken.json was not loaded');
  await expect(alert).toContainText('walls[0][3]');
  expect(await sceneOf(page)).toEqual(before);

  await page.getByLabel('Import scene').setInputFiles({ name: 'notjson.json', mimeType: 'application/json', buffer: Buffer.from('{ walls: oops') });
  await expect(page.getByRole('alert').filter({ hasText: 'notjson.json was not loaded' })).toBeVisible();
  expect(await sceneOf(page)).toEqual(before);
});

test('a shared link reloads the same scene, seed and settings', async ({ page, context }) => {
  await openApp(page);
  await page.getByRole('button', { name: 'Draw walls' }).click();
  await dragWorld(page, [1, 2], [1, 3.5]);
  await page.getByLabel('Seed').fill('1234');
  await page.getByLabel('Seed').press('Enter');
  await page.getByLabel('SLAM', { exact: true }).selectOption('seed');
  const scene = await sceneOf(page);
  await page.getByRole('button', { name: 'Share link' }).click();
  await expect(page).toHaveURL(/#run=/);
  const url = page.url();

  // A fresh browser context (no autosave) opening the link.
  const other = await context.browser()!.newContext();
  const p2 = await other.newPage();
  const errors: string[] = [];
  p2.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  await p2.goto(url);
  await p2.waitForFunction(() => 'rumbo' in window);
  expect(await sceneOf(p2)).toEqual(scene);
  await expect(p2.getByLabel('Seed')).toHaveValue('1234');
  await expect(p2.getByLabel('SLAM', { exact: true })).toHaveValue('seed');
  expect(errors).toEqual([]);
  await other.close();
});

test('a damaged link is reported and the default scene loads', async ({ page }) => {
  await page.goto('/#run=eJzLSM3JyVcozy_KSQEAGgQEXQ');
  await expect(page.getByRole('alert')).toContainText('link');
  expect((await sceneOf(page)).name).toMatch(/seed/i);
});

test('autosave: a reload keeps the edited scene', async ({ page }) => {
  await openApp(page);
  await page.getByRole('button', { name: 'Draw walls' }).click();
  await dragWorld(page, [7, 1], [9, 1]);
  const scene = await sceneOf(page);
  await page.waitForFunction(() => (localStorage.getItem('rumbo.autosave.v1') ?? '').includes('[7,1,9,1]'));
  await page.reload();
  await page.waitForFunction(() => 'rumbo' in window);
  expect(await sceneOf(page)).toEqual(scene);
});

test('drop a scene file on the page to load it', async ({ page }) => {
  await openApp(page);
  const maze = JSON.stringify({ format: 'rumbo-scene', version: 1, name: 'Dropped box', walls: [[0, 0, 4, 0], [4, 0, 4, 3], [4, 3, 0, 3], [0, 3, 0, 0]], start: { x: 1, y: 1, theta: 0 }, goal: { x: 3, y: 2 }, seed: 8 });
  await page.evaluate((text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], 'box.json', { type: 'application/json' }));
    document.dispatchEvent(new DragEvent('dragenter', { dataTransfer: dt, bubbles: true }));
    document.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, maze);
  await expect.poll(async () => (await sceneOf(page)).name).toBe('Dropped box');
  expect(await wallCount(page)).toBe(4);
  await expect(page.getByLabel('Seed')).toHaveValue('8');
  await expect(page.locator('#drop-hint')).toBeHidden();
});
