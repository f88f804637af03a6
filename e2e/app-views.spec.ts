import { differingPixels, expect, metric, openApp, pngStats, test } from './fixtures.js';

/** Steps n scans and waits until the page shows `total` scans done. */
async function stepScans(page: import('@playwright/test').Page, n: number, total = n): Promise<void> {
  for (let i = 0; i < n; i++) await page.getByRole('button', { name: 'Step' }).click();
  await expect.poll(() => metric(page, 'Scans')).toBe(String(total));
}

test('the 3D view renders the scene with WebGL, and follows the robot', async ({ page }) => {
  await openApp(page);
  await stepScans(page, 3);
  await page.getByRole('tab', { name: '3D' }).click();
  const canvas = page.locator('#view3d-host canvas');
  await expect(canvas).toBeVisible();
  await page.waitForTimeout(500);
  const a = await pngStats(await canvas.screenshot());
  // Not blank: walls, floor map, robot and scan points give many colours.
  expect(a.colours).toBeGreaterThan(30);
  const gl = await canvas.evaluate((c: HTMLCanvasElement) => (c.getContext('webgl2') ?? c.getContext('webgl')) !== null);
  expect(gl).toBe(true);

  await page.getByLabel('Follow robot').check();
  await stepScans(page, 4, 7);
  await page.waitForTimeout(300);
  const b = await pngStats(await canvas.screenshot());
  expect(differingPixels(a.data, b.data)).toBeGreaterThan(1000);
  await page.getByRole('tab', { name: '2D' }).click();
  await expect(page.locator('#canvas2d')).toBeVisible();
});

test('without WebGL the 3D view says so and the 2D app still works', async ({ page }) => {
  await page.addInitScript(() => {
    const orig = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (this: HTMLCanvasElement, type: string, ...rest: unknown[]) {
      if (type.startsWith('webgl') || type === 'experimental-webgl') return null;
      return (orig as (...a: unknown[]) => RenderingContext | null).call(this, type, ...rest);
    } as typeof HTMLCanvasElement.prototype.getContext;
  });
  await openApp(page);
  await page.getByRole('tab', { name: '3D' }).click();
  await expect(page.getByRole('alert').filter({ hasText: 'The 3D view needs WebGL' })).toBeVisible();
  await page.getByRole('tab', { name: '2D' }).click();
  await stepScans(page, 2);
  const shot = await pngStats(await page.locator('#canvas2d').screenshot());
  expect(shot.colours).toBeGreaterThan(10);
});

test('toggling layers changes the picture, and toggling back restores it', async ({ page }) => {
  await openApp(page);
  await stepScans(page, 10);
  const canvas = page.locator('#canvas2d');
  const shot = async (): Promise<Uint8Array> => {
    await page.waitForTimeout(150);
    return (await pngStats(await canvas.screenshot())).data;
  };
  const base = await shot();
  for (const name of ['LDS rays', 'Clusters', 'Extracted segments']) {
    await page.getByRole('checkbox', { name }).check();
    const on = await shot();
    expect(differingPixels(base, on), `${name} on`).toBeGreaterThan(100);
    await page.getByRole('checkbox', { name }).uncheck();
  }
  for (const name of ['True walls', 'Occupancy grid', 'LDS points', 'Robot', 'Planned path', 'Start and goal']) {
    await page.getByRole('checkbox', { name }).uncheck();
    const off = await shot();
    expect(differingPixels(base, off), `${name} off`).toBeGreaterThan(20);
    await page.getByRole('checkbox', { name }).check();
  }
  expect(differingPixels(base, await shot())).toBe(0);
});

test('manual driving: holding S backs the robot up (no planner ever reverses)', async ({ page }) => {
  await openApp(page);
  type W = { rumbo: { run: { truePose: { x: number; y: number; theta: number } | null } } };
  await page.getByText('1×', { exact: true }).click();
  await page.getByRole('button', { name: 'Play' }).click();
  await expect.poll(() => page.evaluate(() => (window as unknown as W).rumbo.run.truePose !== null)).toBe(true);
  await page.locator('#canvas2d').focus();
  const pose = async () => (await page.evaluate(() => (window as unknown as W).rumbo.run.truePose))!;
  await page.keyboard.down('s');
  // The planner may have begun its first turn before the key reaches the Pilot's worker, and the
  // wheels ramp from what they did: measure from a moment after the key is down, along the
  // heading the robot then has (teleop's S is a straight reverse).
  await page.waitForTimeout(800);
  const backed = async (from: { x: number; y: number; theta: number }) => {
    let now = from;
    await expect
      .poll(async () => {
        now = await pose();
        return (now.x - from.x) * Math.cos(from.theta) + (now.y - from.y) * Math.sin(from.theta);
      }, { timeout: 6000, message: `backing 10 cm from ${JSON.stringify(from)}` })
      .toBeLessThan(-0.1);
    return now;
  };
  // Backing up at all; then, once backing (under load the wheels may still have been ramping out
  // of a turn after the 800 ms, CI: 0.23 rad), straight back: the heading stays where it was.
  const before = await backed(await pose());
  const after = await backed(before);
  await page.keyboard.up('s');
  await page.getByRole('button', { name: 'Pause' }).click();
  expect(Math.abs(Math.atan2(Math.sin(after.theta - before.theta), Math.cos(after.theta - before.theta)))).toBeLessThan(0.2);
});

test('settings: seed SLAM with the bug planner and thesis noise runs and draws its line map', async ({ page }) => {
  await openApp(page);
  await page.getByLabel('SLAM', { exact: true }).selectOption('seed');
  await page.getByLabel('Planner', { exact: true }).selectOption('bug');
  await page.getByLabel('LDS noise').selectOption('seed');
  await page.getByLabel('Odometry noise').selectOption('seed');
  const scene = await page.evaluate(() => (window as unknown as { rumbo: { doc: { scene: { noise: { lidar: { model: string }; odometry: { model: string } } } } } }).rumbo.doc.scene.noise);
  expect(scene.lidar.model).toBe('seed');
  expect(scene.odometry.model).toBe('seed');
  await stepScans(page, 12);
  const lines = await page.evaluate(() => (window as unknown as { rumbo: { run: { lines: Float64Array } } }).rumbo.run.lines.length / 4);
  expect(lines).toBeGreaterThan(3);
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText('Paused');
});
