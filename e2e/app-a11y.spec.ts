import AxeBuilder from '@axe-core/playwright';
import type { Page } from '@playwright/test';
import { expect, openApp, test } from './fixtures.js';

/**
 * axe-core (the engine behind most accessibility checkers) on the app's main states. No
 * serious or critical violation may remain: the page is fixed, no rule is switched off.
 */
async function seriousViolations(page: Page): Promise<string[]> {
  const r = await new AxeBuilder({ page }).analyze();
  return r.violations
    .filter((v) => v.impact === 'serious' || v.impact === 'critical')
    .map((v) => `${v.impact} ${v.id}: ${v.help} — ${v.nodes.map((n) => n.target.join(' ')).slice(0, 5).join(', ')}`);
}

async function expectAccessible(page: Page, state: string): Promise<void> {
  expect(await seriousViolations(page), state).toEqual([]);
}

/** A small CARMEN log: a robot creeping along a corridor, 2 m to either wall. */
function corridorLog(scans: number): string {
  const lines = ['# a corridor'];
  for (let i = 0; i < scans; i++) {
    const ranges = Array.from({ length: 180 }, (_, b) => {
      const a = (b * Math.PI) / 180;
      return Math.min(8, 2 / Math.max(0.05, Math.sin(a))).toFixed(3);
    });
    const x = (0.05 * i).toFixed(3);
    const t = (1000 + 0.2 * i).toFixed(3);
    lines.push(`FLASER 180 ${ranges.join(' ')} ${x} 0 0 ${x} 0 0 ${t} host ${t}`);
  }
  return lines.join('\n') + '\n';
}

test('no serious or critical accessibility violation in the editor, its dialogs and menus', async ({ page }) => {
  await openApp(page);
  await expectAccessible(page, 'editor');
  await page.getByRole('heading', { level: 1, name: 'rumbo' }).waitFor();
  for (const landmark of ['banner', 'main', 'complementary', 'contentinfo'] as const) await expect(page.getByRole(landmark)).toHaveCount(1);

  await page.keyboard.press('?');
  await expect(page.getByRole('dialog', { name: 'Keyboard shortcuts' })).toBeVisible();
  await expectAccessible(page, 'help dialog');
  await page.keyboard.press('Escape');

  await page.getByText('Export', { exact: true }).click();
  await expect(page.getByRole('button', { name: 'Export map (PNG)' })).toBeVisible();
  await expectAccessible(page, 'Export menu open');
  // A warning toast (nothing to export yet).
  await page.getByRole('button', { name: 'Export session (MCAP, for Foxglove)' }).click();
  await expect(page.getByRole('status').filter({ hasText: 'Nothing recorded yet' })).toBeVisible();
  await expectAccessible(page, 'a warning toast');

  await page.getByRole('button', { name: 'Type a wall…' }).click();
  const form = page.getByRole('dialog', { name: 'Type a wall' });
  await form.getByLabel('x1 [m]').fill('zz');
  await form.getByRole('button', { name: 'Add wall' }).click();
  await expect(form.locator('#wall-error')).not.toBeEmpty();
  await expectAccessible(page, 'Type a wall dialog with an error');
  await page.keyboard.press('Escape');

  // Settings changed, a toast showing.
  await page.getByLabel('SLAM', { exact: true }).selectOption('seed');
  await page.getByLabel('Seed').fill('-5');
  await page.getByLabel('Seed').press('Enter');
  await expect(page.getByRole('alert')).toBeVisible();
  await expectAccessible(page, 'settings changed, an error toast');

  await page.getByRole('button', { name: 'Robot', exact: true }).click();
  await expect(page.getByRole('dialog', { name: 'Robot link' })).toBeVisible();
  await expectAccessible(page, 'robot dialog');
});

test('no serious or critical accessibility violation while running, when finished, and in a log replay', async ({ page }) => {
  await openApp(page);
  await page.getByRole('button', { name: 'Play' }).click();
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText('Running');
  await expectAccessible(page, 'running');
  await page.getByText('max', { exact: true }).click();
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText('Goal reached', { timeout: 60_000 });
  await expectAccessible(page, 'finished');

  await page.getByRole('tab', { name: '3D' }).click();
  await expect(page.locator('#view3d')).toBeVisible();
  await expectAccessible(page, '3D view');
  await page.getByRole('tab', { name: '2D' }).click();

  await page.getByLabel('Open CARMEN log').setInputFiles({ name: 'corridor.log', mimeType: 'text/plain', buffer: Buffer.from(corridorLog(40)) });
  await expect(page.locator('#replay')).toHaveAttribute('data-state', 'done', { timeout: 60_000 });
  await expectAccessible(page, 'log replay');
  await page.getByRole('button', { name: 'Close log' }).click();

  // Driving the virtual robot: its telemetry panel.
  await page.getByRole('button', { name: 'Robot', exact: true }).click();
  await page.getByRole('dialog', { name: 'Robot link' }).getByRole('button', { name: 'Virtual robot' }).click();
  const panel = page.getByRole('region', { name: 'Robot telemetry' });
  await expect(panel.getByLabel('LDS speed')).toHaveText(/rpm$/, { timeout: 10_000 });
  await expectAccessible(page, 'robot telemetry');
});
