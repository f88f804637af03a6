import type { App } from '../src/ui/app.js';
import { encodeRun } from '../src/ui/share/url-codec.js';
import { runMission } from '../src/pilot/mission.js';
import { narrowScenario } from '../src/scene/narrow.js';
import { expect, test } from './fixtures.js';

type RumboWindow = Window & { rumbo: App };

test('a shared link plays to the same outcome at the same simulated second, at any speed, as rumbo sim', async ({ page }) => {
  // Through 0.45 m doors: the planner replans every scan there, the most decisions per second.
  const { scene } = narrowScenario('narrow-doors-045:3')!;
  const expected = await runMission(scene, { planner: 'grid', slam: 'grid' });
  expect(expected.outcome).toBe('reached');
  const hash = `#${encodeRun({ scene, settings: { slam: 'grid', planner: 'grid' } })}`;
  // As fast as the machine goes, and paced to 16× real time: the page's wall clock differs, the run must not.
  for (const speed of ['max', '16×']) {
    // A fresh page each time: going to the same URL again would keep the last run's outcome on screen.
    await page.goto('about:blank');
    await page.goto(`/${hash}`);
    await page.waitForFunction(() => (window as unknown as RumboWindow).rumbo !== undefined);
    await page.getByText(speed, { exact: true }).click();
    await page.getByRole('button', { name: 'Play' }).click();
    await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText('Goal reached', { timeout: 90_000 });
    const m = await page.evaluate(() => {
      const r = (window as unknown as RumboWindow).rumbo.run;
      return { time: r.metrics!.time, scans: r.metrics!.scans, path: r.metrics!.pathLengthM, collisions: r.metrics!.collisions };
    });
    expect({ time: m.time, scans: m.scans, collisions: m.collisions }, `at ${speed}`).toEqual({ time: expected.simSeconds, scans: expected.steps, collisions: 0 });
    // The browser's JavaScript engine is not Node's: ECMAScript lets Math.sin and the like differ
    // in the last bit between engines, so the path agrees to the micrometre, not to the bit.
    expect(m.path, `at ${speed}`).toBeCloseTo(expected.pathLengthM, 6);
  }
});
