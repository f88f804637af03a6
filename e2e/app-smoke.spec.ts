import { expect, openApp, pngStats, test, wallCount } from './fixtures.js';

test('the app opens with the seed floor drawn and every control labelled', async ({ page }) => {
  await openApp(page);
  await expect(page).toHaveTitle(/rumbo/);
  expect(await wallCount(page)).toBe(11);
  await expect(page.getByLabel('Preset')).toHaveValue('seed-floor');
  for (const name of ['Play', 'Step', 'Reset', 'Undo', 'Redo', 'Export scene', 'Share link', 'Load preset', 'Help']) {
    await expect(page.getByRole('button', { name, exact: true })).toBeVisible();
  }
  for (const name of ['Seed', 'Planner', 'LDS noise', 'Odometry noise', 'Snap to grid']) await expect(page.getByLabel(name, { exact: true })).toBeVisible();
  // The walls are on the canvas: dark wall pixels on the white background.
  const shot = await pngStats(await page.locator('#canvas2d').screenshot());
  let dark = 0;
  for (let i = 0; i < shot.data.length; i += 4) if (shot.data[i]! < 60 && shot.data[i + 1]! < 60 && shot.data[i + 2]! < 80) dark++;
  expect(dark).toBeGreaterThan(2000);
});
