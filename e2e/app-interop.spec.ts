import { readFile } from 'node:fs/promises';
import type { Download, Page } from '@playwright/test';
import { readMcap } from '../tests/io/mcap/mcap-reader.js';
import { parseTum } from '../src/io/tum/index.js';
import { expect, metric, openApp, sceneOf, test, wallCount } from './fixtures.js';

/** Chooses an item of the Export menu and waits for the downloads it starts. */
async function exportItem(page: Page, name: string, files = 1): Promise<Download[]> {
  await page.getByText('Export', { exact: true }).click();
  const downloads: Download[] = [];
  const all = new Promise<void>((resolve) => {
    const on = (d: Download): void => {
      downloads.push(d);
      if (downloads.length === files) {
        page.off('download', on);
        resolve();
      }
    };
    page.on('download', on);
  });
  await page.getByRole('button', { name }).click();
  await all;
  return downloads;
}

async function text(d: Download): Promise<string> {
  return readFile((await d.path())!, 'utf8');
}

/** Plays the current scene as fast as possible until it ends; returns the outcome's text. */
async function runToOutcome(page: Page, timeout = 90_000): Promise<string> {
  await page.getByText('max', { exact: true }).click();
  await page.getByRole('button', { name: 'Play' }).click();
  const outcome = page.getByRole('status', { name: 'Outcome' });
  await expect(outcome).toHaveText(/^(Goal reached|Unreachable|Collision|Timed out)/, { timeout });
  return (await outcome.textContent()) ?? '';
}

test('a mission exports its trajectory as TUM for evo (scan stamps, estimate and truth in one frame) and the session as MCAP for Foxglove', async ({ page }) => {
  await openApp(page);
  expect(await runToOutcome(page)).toBe('Goal reached');
  const scans = Number(await metric(page, 'Scans'));

  const [tsvDl] = await exportItem(page, 'Export trajectory (TSV)');
  const tsvStamps = (await text(tsvDl!))
    .trim()
    .split('\n')
    .slice(1)
    .map((l) => Number(l.split('\t')[1]));
  const tum = await exportItem(page, 'Export trajectory (TUM, for evo)', 2);
  expect(tum.map((d) => d.suggestedFilename()).sort()).toEqual(['groundtruth.tum', 'trajectory.tum']);
  const est = parseTum(await text(tum.find((d) => d.suggestedFilename() === 'trajectory.tum')!));
  const truth = parseTum(await text(tum.find((d) => d.suggestedFilename() === 'groundtruth.tum')!));
  expect(est).toHaveLength(scans);
  expect(truth).toHaveLength(scans);
  // One stamp per scan: the scans' own (the simulator's clock starts with the first revolution at 0.2 s).
  est.forEach((p, i) => expect(p.stamp).toBeCloseTo(tsvStamps[i]!, 3));
  expect(est[0]!.stamp).toBeCloseTo(0.2, 6);
  expect(truth.map((p) => p.stamp)).toEqual(est.map((p) => p.stamp));
  // Both in the map frame: they start together at its origin and end near each other (SLAM tracked the robot).
  expect(Math.hypot(truth[0]!.pose.x, truth[0]!.pose.y)).toBeLessThan(1e-6);
  expect(Math.hypot(est.at(-1)!.pose.x - truth.at(-1)!.pose.x, est.at(-1)!.pose.y - truth.at(-1)!.pose.y)).toBeLessThan(0.3);

  const [mcapDl] = await exportItem(page, 'Export session (MCAP, for Foxglove)');
  expect(mcapDl!.suggestedFilename()).toBe('seed-floor-seed1.mcap');
  await expect(page.getByRole('status').filter({ hasText: /^Saved seed-floor-seed1\.mcap: \d+ scans/ })).toBeVisible();
  const file = readMcap(new Uint8Array(await readFile((await mcapDl!.path())!)));
  expect(file.complete).toBe(true);
  expect(file.header.profile).toBe('ros2');
  expect([...file.channels.keys()].sort()).toEqual(['/goal', '/ground_truth/pose', '/map', '/odom', '/plan', '/scan', '/slam/pose', '/tf', '/tf_static']);
  const count = (topic: string): number => file.messages.filter((m) => m.topic === topic).length;
  for (const topic of ['/scan', '/odom', '/tf', '/slam/pose', '/ground_truth/pose']) expect(count(topic), topic).toBe(scans);
  expect(count('/tf_static')).toBe(1);
  expect(count('/goal')).toBe(1);
  // The map as it grew, every few simulated seconds.
  expect(count('/map')).toBeGreaterThan(est.at(-1)!.stamp / 10);
  expect(file.metadata.get('rumbo')?.get('scene')).toBe('Seed floor');
  // In time order, and the scans carry the same stamps as the TUM file: a LaserScan's header is
  // beam 0 (ROS), rumbo's stamp the beam measured last, time_increment × (beams − 1) later for a
  // counter-clockwise swept scan (the simulator's realistic LDS).
  const times = file.messages.map((m) => m.logTime);
  expect(times.every((t, i) => i === 0 || t >= times[i - 1]!)).toBe(true);
  const scanStamps = file.messages.filter((m) => m.topic === '/scan').map((m) => {
    const msg = m.msg as { header: { stamp: { sec: number; nanosec: number } }; time_increment: number; ranges: ArrayLike<number> };
    const s = msg.header.stamp;
    return s.sec + s.nanosec / 1e9 + Math.max(0, msg.time_increment) * (msg.ranges.length - 1);
  });
  scanStamps.forEach((s, i) => expect(s).toBeCloseTo(est[i]!.stamp, 6));
});

test('MCAP export before anything ran says so', async ({ page }) => {
  await openApp(page);
  await page.getByText('Export', { exact: true }).click();
  await page.getByRole('button', { name: 'Export session (MCAP, for Foxglove)' }).click();
  await expect(page.getByRole('status').filter({ hasText: 'Nothing recorded yet: run the robot or replay a log first' })).toBeVisible();
});

test('rumbo\'s own exported map imports as a scene (file picker, both files) and a mission runs on it to the goal', async ({ page }, info) => {
  test.setTimeout(180_000);
  await openApp(page);
  expect(await runToOutcome(page)).toBe('Goal reached');
  const [yaml, pgm] = await exportItem(page, 'Export map (YAML + PGM)', 2);
  const paths = [info.outputPath(yaml!.suggestedFilename()), info.outputPath(pgm!.suggestedFilename())];
  await yaml!.saveAs(paths[0]!);
  await pgm!.saveAs(paths[1]!);
  expect(paths.map((p) => p.split('/').pop()).sort()).toEqual(['map.pgm', 'map.yaml']);

  await page.getByLabel('Import ROS map (YAML + PGM)').setInputFiles(paths);
  await expect(page.getByRole('status').filter({ hasText: /^Loaded map\.yaml \+ map\.pgm: \d+×\d+ cells → \d+ walls; start and goal picked in free space/ })).toBeVisible();
  const scene = await sceneOf(page);
  expect(scene.name).toBe('map');
  expect(scene.walls.length).toBeGreaterThan(8);
  expect(await wallCount(page)).toBe(scene.walls.length);
  // The run was reset for the new scene; the picked start and goal are editable like any other.
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText('Ready');
  expect(await runToOutcome(page, 150_000)).toBe('Goal reached');
  expect(await metric(page, 'Collisions')).toBe('0');
  // Importing is one undo step: the seed floor comes back.
  await page.keyboard.press('Control+z');
  expect((await sceneOf(page)).name).toBe('Seed floor');
});

/** A 6 m × 5 m room at 10 cm drawn as map_server allows by hand: negated, ASCII PGM, scale mode. */
function handDrawnRoom(): { yaml: string; pgm: string } {
  const w = 60;
  const h = 50;
  const rows: string[] = [];
  for (let r = 0; r < h; r++) {
    const row: number[] = [];
    for (let c = 0; c < w; c++) {
      const wall = r < 2 || r >= h - 2 || c < 2 || c >= w - 2 || (c >= 28 && c < 30 && r >= 12);
      // negate: 1, so occupied pixels are bright: 230 → p 0.90 > 0.8; free 10 → p 0.04 < 0.1.
      row.push(wall ? 230 : 10);
    }
    rows.push(row.join(' '));
  }
  const pgm = `P2\n# a hand-drawn room with a dividing wall\n${w} ${h}\n255\n${rows.join('\n')}\n`;
  const yaml = [
    '# Lab 2, drawn by hand',
    'image: "lab #2.pgm"',
    'mode: "scale"',
    'resolution: 0.1',
    'origin:',
    '  - -3.0',
    '  - -2.5',
    '  - 0.0',
    'negate: 1',
    'occupied_thresh: 0.8',
    'free_thresh: 0.1',
    '',
  ].join('\n');
  return { yaml, pgm };
}

/** Drops files on the page as a file manager would. */
async function dropFiles(page: Page, files: { name: string; text: string }[]): Promise<void> {
  await page.evaluate((list) => {
    const dt = new DataTransfer();
    for (const f of list) dt.items.add(new File([f.text], f.name));
    document.dispatchEvent(new DragEvent('dragenter', { dataTransfer: dt, bubbles: true }));
    document.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, files);
}

test('a hand-written map_server YAML with every optional field imports by drag and drop, and a mission runs on it', async ({ page }) => {
  test.setTimeout(180_000);
  await openApp(page);
  const { yaml, pgm } = handDrawnRoom();
  await dropFiles(page, [
    { name: 'lab #2.pgm', text: pgm },
    { name: 'lab2.yaml', text: yaml },
  ]);
  await expect(page.getByRole('status').filter({ hasText: /^Loaded lab2\.yaml \+ lab #2\.pgm: 60×50 cells → \d+ walls/ })).toBeVisible();
  const scene = await sceneOf(page);
  expect(scene.name).toBe('lab2');
  const xs = scene.walls.flatMap((w) => [w[0], w[2]]);
  expect(Math.min(...xs)).toBeCloseTo(-3, 6);
  expect(Math.max(...xs)).toBeCloseTo(3, 6);
  expect(await runToOutcome(page, 150_000)).toBe('Goal reached');
  expect(await metric(page, 'Collisions')).toBe('0');
  await expect(page.locator('#drop-hint')).toBeHidden();
});

test('a broken map says why in one message and the scene stays; a map too big for a link says so instead of making one', async ({ page }) => {
  await openApp(page);
  const before = await sceneOf(page);
  const { yaml, pgm } = handDrawnRoom();
  await page.getByLabel('Import ROS map (YAML + PGM)').setInputFiles([
    { name: 'lab2.yaml', mimeType: 'text/yaml', buffer: Buffer.from(yaml) },
    { name: 'lab #2.pgm', mimeType: 'image/x-portable-graymap', buffer: Buffer.from(pgm.slice(0, pgm.length / 2)) },
  ]);
  await expect(page.getByRole('alert')).toHaveText(/^lab #2\.pgm was not loaded: PGM: pixel \d+ \(row \d+, column \d+\), line \d+: missing \(3000 pixels expected\)$/);
  expect(await sceneOf(page)).toEqual(before);
  await page.getByLabel('Import ROS map (YAML + PGM)').setInputFiles([{ name: 'lab2.yaml', mimeType: 'text/yaml', buffer: Buffer.from(yaml) }]);
  await expect(page.getByRole('alert').filter({ hasText: 'lab2.yaml needs its image lab #2.pgm: pick or drop both files together' })).toBeVisible();
  expect(await sceneOf(page)).toEqual(before);

  // A warehouse of a thousand pillars: thousands of walls, more than a link can carry.
  const side = 200;
  const px: number[] = [];
  for (let r = 0; r < side; r++) for (let c = 0; c < side; c++) px.push(r < 2 || c < 2 || r >= side - 2 || c >= side - 2 || (r % 8 < 2 && c % 8 < 2 && r > 5 && c > 5 && r < side - 6 && c < side - 6) ? 0 : 254);
  const pillars = Buffer.concat([Buffer.from(`P5\n${side} ${side}\n255\n`), Buffer.from(px)]);
  await page.getByLabel('Import ROS map (YAML + PGM)').setInputFiles([
    { name: 'pillars.yaml', mimeType: 'text/yaml', buffer: Buffer.from('image: pillars.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n') },
    { name: 'pillars.pgm', mimeType: 'image/x-portable-graymap', buffer: pillars },
  ]);
  await expect(page.getByRole('status').filter({ hasText: /^Loaded pillars\.yaml/ })).toBeVisible();
  const walls = (await sceneOf(page)).walls.length;
  expect(walls).toBeGreaterThan(1000);
  const url = page.url();
  await page.getByRole('button', { name: 'Share link' }).click();
  await expect(page.getByRole('status').filter({ hasText: new RegExp(`^This scene \\(${walls} walls\\) needs a \\d+ kB link, more than a link can safely carry \\(8 kB\\): share it as a file with Export scene instead$`) })).toBeVisible();
  expect(page.url()).toBe(url);
});
