/**
 * `rumbo bench ui-fps [--seconds S] [--port P]`: the page's frame rate while the Pilot worker
 * runs. Starts Vite and the system Chromium (headless, like the e2e tests), opens a scene,
 * plays it at a speed and counts animation frames; when the mission ends it plays it again,
 * so the window is all running time. Prints one row per case; never fails on a figure.
 * Target: ≥ 50 fps on seed-floor at 16× (a display's refresh, with the run at its default speed).
 */
import { existsSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { chromium, type Page } from '@playwright/test';
import { createServer } from 'vite';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');

interface Case {
  preset: string;
  speed: '1×' | '4×' | '16×' | 'max';
  layers?: string[];
  note: string;
}

const CASES: Case[] = [
  { preset: 'seed-floor', speed: '16×', note: 'the target' },
  { preset: 'seed-floor', speed: 'max', note: 'as fast as the worker goes' },
  { preset: 'office', speed: '16×', layers: ['LDS rays', 'Clusters', 'Extracted segments'], note: 'every scan layer on' },
];

async function measure(page: Page, c: Case, seconds: number): Promise<string> {
  await page.goto('/');
  await page.evaluate('localStorage.clear()');
  await page.waitForFunction('"rumbo" in window');
  await page.getByLabel('Preset').selectOption(c.preset);
  await page.getByRole('button', { name: 'Load preset' }).click();
  for (const l of c.layers ?? []) await page.getByRole('checkbox', { name: l }).check();
  await page.getByText(c.speed, { exact: true }).click();
  // Scripts as strings: tsx's helper names (__name) do not exist in the page.
  await page.evaluate(`(() => {
    window.__frames = [];
    const loop = (t) => { window.__frames.push(t); requestAnimationFrame(loop); };
    requestAnimationFrame(loop);
  })()`);
  const simTime = (): Promise<number> => page.evaluate('window.rumbo.run.metrics ? window.rumbo.run.metrics.time : 0') as Promise<number>;
  await page.getByRole('button', { name: 'Play' }).click();
  const t0 = Date.now();
  let sim = 0;
  let lastSim = 0;
  let missions = 1;
  while (Date.now() - t0 < seconds * 1000) {
    await page.waitForTimeout(250);
    const s = await simTime();
    sim += s >= lastSim ? s - lastSim : s;
    lastSim = s;
    if (await page.getByRole('button', { name: 'Play' }).isVisible()) {
      // The mission ended (or stopped): play it again from the start.
      missions++;
      lastSim = 0;
      await page.getByRole('button', { name: 'Play' }).click();
    }
  }
  const frames = (await page.evaluate('window.__frames.slice()')) as number[];
  const wall = (Date.now() - t0) / 1000;
  const span = frames.length > 1 ? (frames[frames.length - 1]! - frames[0]!) / 1000 : 1;
  const dts: number[] = [];
  for (let i = 1; i < frames.length; i++) dts.push(frames[i]! - frames[i - 1]!);
  dts.sort((a, b) => a - b);
  const p95 = dts[Math.floor(dts.length * 0.95)] ?? 0;
  const long = dts.filter((d) => d > 50).length;
  // The worst one-second window.
  let worst = Infinity;
  for (let i = 0, j = 0; i < frames.length; i++) {
    while (j < frames.length && frames[j]! - frames[i]! < 1000) j++;
    if (j >= frames.length) break;
    worst = Math.min(worst, j - i);
  }
  const fps = (frames.length - 1) / span;
  return [
    `${c.preset} @ ${c.speed}`.padEnd(20),
    `${fps.toFixed(1)} fps`.padStart(10),
    `${Number.isFinite(worst) ? worst : '—'} fps`.padStart(9),
    `${p95.toFixed(1)} ms`.padStart(9),
    String(long).padStart(6),
    `${(sim / wall).toFixed(1)}×`.padStart(8),
    String(missions).padStart(8),
    `  ${c.note}`,
  ].join(' ');
}

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({ args, options: { seconds: { type: 'string', default: '8' }, port: { type: 'string', default: process.env.RUMBO_BENCH_PORT ?? '5302' } } });
  const seconds = Number(values.seconds);
  const port = Number(values.port);
  const server = await createServer({ root: ROOT, configFile: resolve(ROOT, 'vite.config.ts'), logLevel: 'error', server: { port, strictPort: true, host: '127.0.0.1', hmr: false, watch: null } });
  await server.listen();
  const exe = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
  const base = ['--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'];
  if (typeof process.getuid === 'function' && process.getuid() === 0) base.push('--no-sandbox');
  // Two compositors: Chromium's own headless default (software, like a desktop without GPU
  // acceleration), and the e2e flags (GL through SwiftShader, needed for the 3D view headless,
  // which is much slower on a busy CPU than a real GPU).
  const configs = [
    { name: 'headless default (software compositing)', args: base },
    { name: 'e2e flags (SwiftShader GL compositing)', args: [...base, '--enable-unsafe-swiftshader', '--use-angle=swiftshader'] },
  ];
  const load = (await import('node:os')).loadavg()[0]!;
  process.stdout.write(`ui-fps: headless Chromium, 1280×800, ${seconds} s per case; frame rate = animation frames per second of the page; load average ${load.toFixed(1)} on ${(await import('node:os')).cpus().length} cores\n`);
  try {
    for (const cfg of configs) {
      const browser = await chromium.launch({ executablePath: existsSync(exe) ? exe : undefined, args: cfg.args });
      try {
        const page = await browser.newPage({ viewport: { width: 1280, height: 800 }, baseURL: `http://127.0.0.1:${port}` });
        process.stdout.write(`\n${cfg.name}\n`);
        process.stdout.write(`${'case'.padEnd(20)} ${'mean'.padStart(10)} ${'worst 1 s'.padStart(9)} ${'p95 frame'.padStart(9)} ${'>50ms'.padStart(6)} ${'sim/wall'.padStart(8)} ${'missions'.padStart(8)}\n`);
        for (const c of CASES) process.stdout.write((await measure(page, c, seconds)) + '\n');
      } finally {
        await browser.close();
      }
    }
  } finally {
    await server.close();
  }
}
