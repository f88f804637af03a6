import { readFile } from 'node:fs/promises';
import { join } from 'node:path';
import { readMcap } from '../tests/io/mcap/mcap-reader.js';
import { expect, metric, openApp, SHARED_DIR, test } from './fixtures.js';

const ACES = join(SHARED_DIR, 'datasets', 'aces-corrected.log.gz');

test('replay a shared CARMEN log (.gz): progress reaches 100 %, the timeline seeks, the map exports', async ({ page }, info) => {
  test.setTimeout(180_000);
  await openApp(page);
  await page.getByLabel('Open CARMEN log').setInputFiles(ACES);
  const region = page.getByRole('region', { name: 'Log replay' });
  await expect(region).toBeVisible();
  await expect(region).toContainText('aces-corrected.log.gz');
  await expect(page.locator('#replay')).toHaveAttribute('data-state', 'done', { timeout: 150_000 });
  await expect(region).toContainText('100%');
  await expect(page.getByLabel('Log progress')).toHaveJSProperty('value', 1);
  await expect.poll(() => metric(page, 'Scans')).toBe('440');

  // Seek to the middle: the metrics follow the timeline.
  const timeline = page.getByRole('slider', { name: 'Timeline' });
  await timeline.fill('219');
  await expect.poll(() => metric(page, 'Scans')).toBe('220');
  await expect(region).toContainText('scan 220 / 440');
  // Replay plays the log back from there.
  await region.getByRole('button', { name: 'Replay' }).click();
  await expect.poll(async () => Number(await metric(page, 'Scans'))).toBeGreaterThan(235);
  await region.getByRole('button', { name: 'Pause replay' }).click();
  await expect(region.getByRole('button', { name: 'Replay' })).toBeVisible();
  // The panel refreshes five times a second: let it catch up, then nothing moves.
  await page.waitForTimeout(400);
  const paused = Number(await metric(page, 'Scans'));
  await page.waitForTimeout(600);
  expect(Number(await metric(page, 'Scans'))).toBe(paused);

  // Export the map: a ROS map_server YAML and a trinary PGM.
  await page.getByText('Export', { exact: true }).click();
  const yamlP = page.waitForEvent('download', (d) => d.suggestedFilename() === 'map.yaml');
  const pgmP = page.waitForEvent('download', (d) => d.suggestedFilename() === 'map.pgm');
  await page.getByRole('button', { name: 'Export map (YAML + PGM)' }).click();
  const [yamlDl, pgmDl] = await Promise.all([yamlP, pgmP]);
  expect(yamlDl.suggestedFilename()).toBe('map.yaml');
  const yamlPath = info.outputPath('map.yaml');
  const pgmPath = info.outputPath('map.pgm');
  await yamlDl.saveAs(yamlPath);
  await pgmDl.saveAs(pgmPath);
  const yaml = await readFile(yamlPath, 'utf8');
  expect(yaml).toContain('image: map.pgm');
  expect(yaml).toMatch(/resolution: 0\.\d+/);
  const pgm = await readFile(pgmPath);
  const header = pgm.subarray(0, 64).toString('latin1');
  expect(header.startsWith('P5')).toBe(true);
  const [w, h] = header.split('\n').filter((l) => !l.startsWith('#'))[1]!.split(' ').map(Number);
  expect(w! * h!).toBeGreaterThan(10_000);
  // A real map: free, occupied and unknown cells are all there.
  const body = pgm.subarray(pgm.length - w! * h!);
  const counts = new Map<number, number>();
  for (const v of body) counts.set(v, (counts.get(v) ?? 0) + 1);
  expect(counts.get(254) ?? 0).toBeGreaterThan(1000);
  expect(counts.get(0) ?? 0).toBeGreaterThan(200);
  expect(counts.get(205) ?? 0).toBeGreaterThan(1000);

  // The replayed log as MCAP for Foxglove: every scan through SLAM, the map as it grew.
  await page.getByText('Export', { exact: true }).click();
  const [mcapDl] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Export session (MCAP, for Foxglove)' }).click()]);
  expect(mcapDl.suggestedFilename()).toBe('aces-corrected.mcap');
  const file = readMcap(new Uint8Array(await readFile((await mcapDl.path())!)));
  expect(file.complete).toBe(true);
  const count = (topic: string): number => file.messages.filter((m) => m.topic === topic).length;
  for (const topic of ['/scan', '/odom', '/tf', '/slam/pose']) expect(count(topic), topic).toBe(440);
  // A log has no planner and (this one) no TRUEPOS: those channels stay empty.
  expect([count('/plan'), count('/goal'), count('/ground_truth/pose')]).toEqual([0, 0, 0]);
  expect(count('/map')).toBeGreaterThan(5);
  expect(file.metadata.get('rumbo')?.get('source')).toBe('aces-corrected.log.gz');
  await expect(page.getByRole('status').filter({ hasText: /^Saved aces-corrected\.mcap: 440 scans over \d+\.\d s/ })).toBeVisible();
});

test('a file that is not a CARMEN log says why; the scene stays', async ({ page }) => {
  await openApp(page);
  const walls = await page.getByLabel('Wall count').textContent();
  await page.getByLabel('Open CARMEN log').setInputFiles({ name: 'notes.log', mimeType: 'text/plain', buffer: Buffer.from('hello world\nthis is not a log\n') });
  await expect(page.getByRole('alert')).toContainText('notes.log');
  await expect(page.getByRole('alert')).toContainText(/no laser scans/);
  // Back to the scene by itself, untouched.
  await expect(page.getByRole('region', { name: 'Log replay' })).toBeHidden();
  await expect(page.getByLabel('Wall count')).toHaveText(walls!);
  expect(await page.evaluate(() => (window as unknown as { rumbo: { currentScene(): { walls: unknown[] } } }).rumbo.currentScene().walls.length)).toBe(Number(walls!.split(' ')[0]));
});
