import { expect, metric, openApp, test } from './fixtures.js';

/**
 * A fixed scene, seed and step count gives the same picture, pixel for pixel within a small
 * tolerance (fonts and anti-aliasing). The canvas shows no clock or frame rate.
 * The picture is the simulator's (true walls, the LDS rays and points, the scan's clusters and
 * segments, the true trajectory, the robot) driven by the thesis's bug planner: the SLAM maps
 * and the grid planner's path, still being tuned, are left out so the baseline tracks the app.
 * Update after an intended change with: npx playwright test e2e/app-baseline.spec.ts --update-snapshots
 */
test('seed floor, seed 1, 25 scans matches the committed baseline', async ({ page }) => {
  await openApp(page);
  await page.getByLabel('Seed').fill('1');
  await page.getByLabel('Seed').press('Enter');
  await page.getByLabel('SLAM', { exact: true }).selectOption('seed');
  await page.getByLabel('Planner', { exact: true }).selectOption('bug');
  for (const name of ['Occupancy grid', 'Line map', 'Planned path', 'Odometry trajectory', 'Estimated trajectory']) await page.getByRole('checkbox', { name }).uncheck();
  for (const name of ['LDS rays', 'Clusters', 'Extracted segments']) await page.getByRole('checkbox', { name }).check();
  for (let i = 0; i < 25; i++) await page.getByRole('button', { name: 'Step' }).click();
  await expect.poll(() => metric(page, 'Scans')).toBe('25');
  await page.mouse.move(0, 0);
  await page.waitForTimeout(300);
  await expect(page.locator('#canvas2d')).toHaveScreenshot('seed-floor-seed1-25-scans.png', { maxDiffPixelRatio: 0.005, threshold: 0.2 });
});
