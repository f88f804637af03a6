import { clickWorld, dragWorld, expect, openApp, sceneOf, test, wallCount } from './fixtures.js';

test('undo and redo a drawn wall with the keyboard and the buttons', async ({ page }) => {
  await openApp(page);
  const n0 = await wallCount(page);
  await page.getByRole('button', { name: 'Draw walls' }).click();
  await dragWorld(page, [1, 1], [3, 1]);
  expect(await wallCount(page)).toBe(n0 + 1);
  expect((await sceneOf(page)).walls.at(-1)).toEqual([1, 1, 3, 1]);

  await page.keyboard.press('Control+z');
  expect(await wallCount(page)).toBe(n0);
  await page.keyboard.press('Control+Shift+z');
  expect(await wallCount(page)).toBe(n0 + 1);
  await page.getByRole('button', { name: 'Undo' }).click();
  expect(await wallCount(page)).toBe(n0);
  await page.getByRole('button', { name: 'Redo' }).click();
  expect(await wallCount(page)).toBe(n0 + 1);
  await expect(page.getByRole('button', { name: 'Redo' })).toBeDisabled();
});

test('select a wall and delete it; undo brings it back', async ({ page }) => {
  await openApp(page);
  const before = await sceneOf(page);
  // The seed floor's outer wall along y = 0 from x = 0 to 10.
  const idx = before.walls.findIndex((w) => w[1] === 0 && w[3] === 0);
  expect(idx).toBeGreaterThanOrEqual(0);
  const w = before.walls[idx]!;
  await page.getByRole('button', { name: 'Select' }).click();
  await clickWorld(page, (w[0] + w[2]) / 2, 0);
  await expect(page.getByRole('button', { name: 'Delete', exact: true })).toBeEnabled();
  await page.keyboard.press('Delete');
  const after = await sceneOf(page);
  expect(after.walls).toHaveLength(before.walls.length - 1);
  expect(after.walls).not.toContainEqual(w);
  await page.keyboard.press('Control+z');
  expect((await sceneOf(page)).walls).toEqual(before.walls);

  // The Delete button does the same.
  await clickWorld(page, (w[0] + w[2]) / 2, 0);
  await page.getByRole('button', { name: 'Delete', exact: true }).click();
  expect(await wallCount(page)).toBe(before.walls.length - 1);
});

test('drag a selected wall to move it, as one undo step', async ({ page }) => {
  await openApp(page);
  await page.getByRole('button', { name: 'Draw walls' }).click();
  await dragWorld(page, [2, 2], [4, 2]);
  await page.getByRole('button', { name: 'Select' }).click();
  await dragWorld(page, [3, 2], [3, 2.5]);
  expect((await sceneOf(page)).walls.at(-1)).toEqual([2, 2.5, 4, 2.5]);
  await page.keyboard.press('Control+z');
  expect((await sceneOf(page)).walls.at(-1)).toEqual([2, 2, 4, 2]);
});

test('polyline: Shift aligns with the axis, double-click ends it', async ({ page }) => {
  await openApp(page);
  const n0 = await wallCount(page);
  await page.getByRole('button', { name: 'Draw walls' }).click();
  await clickWorld(page, 1, 1);
  await page.keyboard.down('Shift');
  await clickWorld(page, 3, 1.27);
  await page.keyboard.up('Shift');
  const { x, y } = await (async () => {
    const box = (await page.locator('#canvas2d').boundingBox())!;
    const s = await page.evaluate(() => (window as unknown as { rumbo: { view: { toScreen(x: number, y: number): { x: number; y: number } } } }).rumbo.view.toScreen(3, 3));
    return { x: box.x + s.x, y: box.y + s.y };
  })();
  await page.mouse.click(x, y);
  await page.mouse.dblclick(x, y);
  const walls = (await sceneOf(page)).walls;
  expect(walls).toHaveLength(n0 + 2);
  expect(walls.slice(-2)).toEqual([
    [1, 1, 3, 1],
    [3, 1, 3, 3],
  ]);
});

test('measure two points in metres; place the goal; help lists the shortcuts', async ({ page }) => {
  await openApp(page);
  await page.getByRole('button', { name: 'Measure' }).click();
  await clickWorld(page, 1, 1);
  await clickWorld(page, 4, 5);
  await expect(page.getByLabel('Measured distance')).toHaveText('Measured: 5.000 m');

  await page.keyboard.press('?');
  const help = page.getByRole('dialog', { name: 'Keyboard shortcuts' });
  await expect(help).toBeVisible();
  await expect(help).toContainText('Play / pause');
  await expect(help).toContainText('Undo');
  await help.getByRole('button', { name: 'Close' }).click();
  await expect(help).toBeHidden();
});

test('Space plays and pauses; R resets; the wheel zooms about the cursor', async ({ page }) => {
  await openApp(page);
  const outcome = page.getByRole('status', { name: 'Outcome' });
  await page.getByText('1×', { exact: true }).click();
  await page.locator('#canvas2d').focus();
  await page.keyboard.press('Space');
  await expect(outcome).toHaveText('Running');
  await expect(page.getByRole('button', { name: 'Pause' })).toBeVisible();
  await page.keyboard.press('Space');
  await expect(outcome).toHaveText('Paused');
  await page.keyboard.press('r');
  await expect(outcome).toHaveText('Ready');

  type V = { rumbo: { view: { scale: number; toWorld(x: number, y: number): { x: number; y: number } } } };
  const box = (await page.locator('#canvas2d').boundingBox())!;
  const at = { x: box.x + 200, y: box.y + 150 };
  const before = await page.evaluate(() => (window as unknown as V).rumbo.view.scale);
  const under = await page.evaluate(() => (window as unknown as V).rumbo.view.toWorld(200, 150));
  await page.mouse.move(at.x, at.y);
  await page.mouse.wheel(0, -300);
  await expect.poll(() => page.evaluate(() => (window as unknown as V).rumbo.view.scale)).toBeGreaterThan(before * 1.2);
  const still = await page.evaluate(() => (window as unknown as V).rumbo.view.toWorld(200, 150));
  expect(Math.hypot(still.x - under.x, still.y - under.y)).toBeLessThan(0.01);
});
