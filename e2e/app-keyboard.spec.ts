import type { Page } from '@playwright/test';
import { clickWorld, expect, metric, openApp, sceneOf, test, wallCount } from './fixtures.js';

const outcome = (page: Page) => page.getByRole('status', { name: 'Outcome' });

/** What the editor said last (the status line, read out politely). */
const said = (page: Page) => page.getByRole('status', { name: 'Editor' });

test('a focused control keeps its keys: Space presses a focused button, typing in a field never fires a shortcut', async ({ page }) => {
  await openApp(page);
  // Space on the focused Export scene button presses it (a download), and does not start the run.
  await page.getByRole('button', { name: 'Export scene' }).focus();
  const [download] = await Promise.all([page.waitForEvent('download'), page.keyboard.press('Space')]);
  expect(download.suggestedFilename()).toBe('seed-floor.json');
  await page.waitForTimeout(300);
  await expect(outcome(page)).toHaveText('Ready');
  await expect(page.getByRole('button', { name: 'Play' })).toBeVisible();
  // Keys that mean nothing to a button still work: 4 is "as fast as possible".
  await page.keyboard.press('4');
  await expect(page.getByRole('radio', { name: 'max' })).toBeChecked();

  // In the seed field, digits and letters are typing: no speed change, no reset, no tool change.
  await page.getByText('16×', { exact: true }).click();
  const seed = page.getByLabel('Seed');
  await seed.fill('');
  await seed.press('1');
  await seed.press('2');
  await seed.press('Space');
  await seed.press('v');
  await expect(page.getByRole('radio', { name: '16×' })).toBeChecked();
  await expect(page.getByRole('button', { name: 'Draw walls' })).toHaveAttribute('aria-pressed', 'true');
  await expect(outcome(page)).toHaveText('Ready');
  // A focused checkbox takes Space (it toggles), not Play.
  const rays = page.getByRole('checkbox', { name: 'LDS rays' });
  const was = await rays.isChecked();
  await rays.focus();
  await page.keyboard.press('Space');
  expect(await rays.isChecked()).toBe(!was);
  await page.waitForTimeout(300);
  await expect(outcome(page)).toHaveText('Ready');
  // A focused select keeps its letters and arrows.
  await page.getByLabel('Planner', { exact: true }).focus();
  await page.keyboard.press('g');
  await expect(page.getByRole('button', { name: 'Draw walls' })).toHaveAttribute('aria-pressed', 'true');
});

test('Escape works wherever the focus is: it closes the help, the Export menu, the wall form, and cancels a polyline', async ({ page }) => {
  await openApp(page);
  await page.keyboard.press('?');
  const help = page.getByRole('dialog', { name: 'Keyboard shortcuts' });
  await expect(help).toBeVisible();
  await page.keyboard.press('Escape');
  await expect(help).toBeHidden();

  await page.getByText('Export', { exact: true }).click();
  await expect(page.getByRole('button', { name: 'Export map (PNG)' })).toBeVisible();
  await page.keyboard.press('Escape');
  await expect(page.getByRole('button', { name: 'Export map (PNG)' })).toBeHidden();
  // From the keyboard: Enter opens the menu, Tab reaches an item, Enter chooses it, the focus comes back to Export.
  await expect(page.getByText('Export', { exact: true })).toBeFocused();
  await page.keyboard.press('Enter');
  for (let i = 0; i < 6; i++) await page.keyboard.press('Tab');
  await expect(page.getByRole('button', { name: 'Export session (MCAP, for Foxglove)' })).toBeFocused();
  await page.keyboard.press('Enter');
  await expect(page.getByRole('status').filter({ hasText: 'Nothing recorded yet' })).toBeVisible();
  await expect(page.getByText('Export', { exact: true })).toBeFocused();
  await expect(page.getByRole('button', { name: 'Export map (PNG)' })).toBeHidden();

  await page.keyboard.press('t');
  const form = page.getByRole('dialog', { name: 'Type a wall' });
  await expect(form).toBeVisible();
  await expect(form.getByLabel('x1 [m]')).toBeFocused();
  await page.keyboard.press('Escape');
  await expect(form).toBeHidden();

  // Two corners of a polyline, then Esc with the seed field focused: the polyline is gone, no wall added.
  const walls = await wallCount(page);
  await clickWorld(page, 2, 2);
  await clickWorld(page, 3, 2);
  expect(await page.evaluate(() => (window as unknown as { rumbo: { tools: { overlay: { polyline: unknown[] } } } }).rumbo.tools.overlay.polyline.length)).toBe(2);
  await page.getByLabel('Seed').focus();
  await page.keyboard.press('Escape');
  expect(await page.evaluate(() => (window as unknown as { rumbo: { tools: { overlay: { polyline: unknown[] } } } }).rumbo.tools.overlay.polyline.length)).toBe(0);
  await page.locator('#canvas2d').focus();
  await page.keyboard.press('Enter');
  expect(await wallCount(page)).toBe(walls);
});

test('a room built from the keyboard alone: typed walls, start and goal moved by arrows, then Space runs it to the goal', async ({ page }) => {
  await openApp(page);
  await page.getByRole('button', { name: 'Clear walls' }).click();
  await page.locator('#canvas2d').focus();

  // Type a wall: a bad entry names its field; each wall added is one undo step; the next starts at the last's end.
  await page.keyboard.press('t');
  const form = page.getByRole('dialog', { name: 'Type a wall' });
  const field = (n: string) => form.getByLabel(`${n} [m]`);
  await field('x1').fill('0');
  await field('y1').fill('0');
  await field('x2').fill('6,5');
  await field('y2').fill('abc');
  await field('y2').press('Enter');
  await expect(form.locator('#wall-error')).toHaveText("y2: 'abc' is not a number of metres");
  await expect(field('y2')).toHaveAttribute('aria-invalid', 'true');
  await expect(field('y2')).toBeFocused();
  expect(await wallCount(page)).toBe(0);
  await field('y2').fill('0');
  await field('y2').press('Enter');
  await expect(form.getByRole('status', { name: 'Last wall added' })).toHaveText('Added a wall from (0, 0) to (6.5, 0) m. The next starts at its end.');
  await expect(field('x1')).toHaveValue('6.5');
  await expect(field('x2')).toBeFocused();
  for (const [x, y] of [
    ['6.5', '4'],
    ['0', '4'],
    ['0', '0'],
  ]) {
    await field('x2').fill(x!);
    await field('y2').fill(y!);
    await page.keyboard.press('Enter');
  }
  await form.getByRole('button', { name: 'Done' }).click();
  await expect(form).toBeHidden();
  expect((await sceneOf(page)).walls).toEqual([
    [0, 0, 6.5, 0],
    [6.5, 0, 6.5, 4],
    [6.5, 4, 0, 4],
    [0, 4, 0, 0],
  ]);
  await page.keyboard.press('Control+z');
  expect(await wallCount(page)).toBe(3);
  await page.keyboard.press('Control+y');
  expect(await wallCount(page)).toBe(4);

  // Select and nudge walls: ] selects the next wall, arrows move it by the snap step (10 cm), Shift by 1 m; Ctrl+Z undoes one press.
  await page.locator('#canvas2d').focus();
  await page.keyboard.press('v');
  await page.keyboard.press(']');
  await expect(said(page)).toHaveText('Wall 1 of 4 selected: (0.00, 0.00) → (6.50, 0.00) m');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('Shift+ArrowDown');
  await expect(said(page)).toHaveText('Moved 1 wall by (0.00, -1.00) m');
  expect((await sceneOf(page)).walls[0]![1]).toBeCloseTo(-1.1, 9);
  await page.keyboard.press('Control+z');
  expect((await sceneOf(page)).walls[0]![1]).toBeCloseTo(-0.1, 9);
  await page.keyboard.press('Control+z');
  expect((await sceneOf(page)).walls[0]).toEqual([0, 0, 6.5, 0]);

  // The start and the goal, moved with their tools by arrows (and the start turned with Q / E).
  const before = await sceneOf(page);
  await page.keyboard.press('p');
  const dx = Math.round((1 - before.start.x) / 0.1);
  const dy = Math.round((1 - before.start.y) / 0.1);
  for (let i = 0; i < Math.abs(dx); i++) await page.keyboard.press(dx > 0 ? 'ArrowRight' : 'ArrowLeft');
  for (let i = 0; i < Math.abs(dy); i++) await page.keyboard.press(dy > 0 ? 'ArrowUp' : 'ArrowDown');
  await page.keyboard.press('q');
  await page.keyboard.press('e');
  await page.keyboard.press('e');
  await page.keyboard.press('Shift+Q');
  await expect(said(page)).toHaveText(/^Start at \(1\.00, 1\.00\) m, heading -?\d+°$/);
  const turned = await sceneOf(page);
  expect(turned.start.x).toBeCloseTo(1, 6);
  expect(turned.start.y).toBeCloseTo(1, 6);
  expect(Math.cos(turned.start.theta - (before.start.theta + Math.PI / 2 - Math.PI / 12))).toBeCloseTo(1, 9);
  await page.keyboard.press('g');
  const gx = Math.round((5.5 - before.goal.x) / 1);
  const gy = Math.round((3 - before.goal.y) / 1);
  for (let i = 0; i < Math.abs(gx); i++) await page.keyboard.press(gx > 0 ? 'Shift+ArrowRight' : 'Shift+ArrowLeft');
  for (let i = 0; i < Math.abs(gy); i++) await page.keyboard.press(gy > 0 ? 'Shift+ArrowUp' : 'Shift+ArrowDown');
  const placed = await sceneOf(page);
  expect(placed.goal.x).toBeCloseTo(before.goal.x + gx, 6);
  expect(placed.goal.y).toBeCloseTo(before.goal.y + gy, 6);
  expect(placed.goal.x).toBeGreaterThan(4.5);
  expect(placed.goal.y).toBeGreaterThan(2);

  // Play from the keyboard (the canvas has the focus), as fast as possible.
  await page.keyboard.press('4');
  await page.keyboard.press('Space');
  await expect(outcome(page)).toHaveText('Goal reached', { timeout: 60_000 });
  expect(await metric(page, 'Collisions')).toBe('0');
});

test('the view tabs follow the ARIA tabs pattern: arrows move between 2D and 3D', async ({ page }) => {
  await openApp(page);
  await page.getByRole('tab', { name: '2D' }).focus();
  await page.keyboard.press('ArrowRight');
  await expect(page.getByRole('tab', { name: '3D' })).toBeFocused();
  await expect(page.getByRole('tab', { name: '3D' })).toHaveAttribute('aria-selected', 'true');
  await expect(page.locator('#view3d')).toBeVisible();
  await page.keyboard.press('Home');
  await expect(page.getByRole('tab', { name: '2D' })).toHaveAttribute('aria-selected', 'true');
  await expect(page.locator('#view2d')).toBeVisible();
  // Space on a focused tab is the tab's, not Play's.
  await page.keyboard.press('Space');
  await page.waitForTimeout(300);
  await expect(outcome(page)).toHaveText('Ready');
});
