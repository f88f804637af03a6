import { readFile } from 'node:fs/promises';
import { clickWorld, dragWorld, expect, metric, openApp, pngStats, sceneOf, test, wallCount } from './fixtures.js';

test('a user draws a closed room, places start and goal, presses play: the robot reaches the goal without touching a wall', async ({ page }) => {
  await openApp(page);
  await page.getByRole('button', { name: 'Clear walls' }).click();
  expect(await wallCount(page)).toBe(0);

  // A 4 m × 3 m room as one polyline; clicking the first corner again closes it.
  await page.getByRole('button', { name: 'Draw walls' }).click();
  const corners: [number, number][] = [
    [2, 1],
    [6, 1],
    [6, 4],
    [2, 4],
    [2, 1],
  ];
  for (const [x, y] of corners) await clickWorld(page, x, y);
  expect(await wallCount(page)).toBe(4);
  const scene = await sceneOf(page);
  expect(scene.walls).toEqual([
    [2, 1, 6, 1],
    [6, 1, 6, 4],
    [6, 4, 2, 4],
    [2, 4, 2, 1],
  ]);

  // Start pose: press at (3, 2) and drag along +x to face +x; goal at (5.2, 3.3).
  await page.getByRole('button', { name: 'Start pose' }).click();
  await dragWorld(page, [3, 2], [4, 2]);
  await page.getByRole('button', { name: 'Goal', exact: true }).click();
  await clickWorld(page, 5.2, 3.3);
  const placed = await sceneOf(page);
  expect(placed.start.x).toBeCloseTo(3, 6);
  expect(placed.start.y).toBeCloseTo(2, 6);
  expect(placed.start.theta).toBeCloseTo(0, 2);
  expect(placed.goal).toEqual({ x: 5.2, y: 3.3 });

  await page.getByLabel('Seed').fill('3');
  await page.getByLabel('Seed').press('Enter');
  await page.getByText('max', { exact: true }).click();
  await page.getByRole('button', { name: 'Play' }).click();
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText('Goal reached', { timeout: 60_000 });
  expect(await metric(page, 'Collisions')).toBe('0');
  const toGoal = Number.parseFloat(await metric(page, 'To goal'));
  expect(toGoal).toBeLessThan(0.2);
  // The true trajectory ends near the goal.
  const end = await page.evaluate(() => {
    const t = (window as unknown as { rumbo: { run: { truePose: { x: number; y: number } | null } } }).rumbo.run.truePose;
    return t;
  });
  expect(Math.hypot(end!.x - 5.2, end!.y - 3.3)).toBeLessThan(0.25);

  // The run exports: its trajectory (one TSV line per scan) and its map as a PNG.
  const scans = Number(await metric(page, 'Scans'));
  await page.getByText('Export', { exact: true }).click();
  const [tsv] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Export trajectory (TSV)' }).click()]);
  const lines = (await readFile((await tsv.path())!, 'utf8')).trim().split('\n');
  expect(lines[0]).toMatch(/^# index\tstamp\tx\ty\ttheta/);
  expect(lines.length - 1).toBe(scans);
  const last = lines.at(-1)!.split('\t').map(Number);
  // Columns 8–10 are the truth in the world frame: the robot ended at the goal.
  expect(Math.hypot(last[8]! - 5.2, last[9]! - 3.3)).toBeLessThan(0.25);
  await page.getByText('Export', { exact: true }).click();
  const [png] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Export map (PNG)' }).click()]);
  expect(png.suggestedFilename()).toBe('map.png');
  const img = await pngStats(await readFile((await png.path())!));
  expect(img.width * img.height).toBeGreaterThan(1000);
  expect(img.colours).toBeGreaterThan(2);
});

test('a goal walled in on all sides ends as unreachable, with the reason shown', async ({ page }) => {
  await openApp(page);
  await page.getByRole('button', { name: 'Draw walls' }).click();
  // A closed 1 m box around the seed floor's goal (1.5, 4.5).
  for (const [x, y] of [
    [1, 4],
    [2, 4],
    [2, 5],
    [1, 5],
    [1, 4],
  ] as const)
    await clickWorld(page, x, y);
  await page.getByText('max', { exact: true }).click();
  await page.getByRole('button', { name: 'Play' }).click();
  const outcome = page.getByRole('status', { name: 'Outcome' });
  await expect(outcome).toHaveText(/^Unreachable: .+/, { timeout: 90_000 });
  await expect(outcome).toHaveAttribute('data-kind', 'unreachable');
  expect(await metric(page, 'Collisions')).toBe('0');
});
