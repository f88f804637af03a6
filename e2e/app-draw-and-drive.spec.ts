import { clickWorld, dragWorld, expect, metric, openApp, sceneOf, test, wallCount } from './fixtures.js';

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
});
