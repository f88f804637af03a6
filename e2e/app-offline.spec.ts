import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, statSync } from 'node:fs';
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { tmpdir } from 'node:os';
import { extname, join, normalize } from 'node:path';
import { expect, REPO_ROOT, test } from './fixtures.js';

/**
 * The production build, served from a sub-path by a plain static server (as GitHub Pages or
 * a lab's file server would), installed by its service worker, then used with no network.
 */
const SUB_PATH = '/lab/tools/rumbo/';
const TYPES: Record<string, string> = {
  '.html': 'text/html',
  '.js': 'text/javascript',
  '.css': 'text/css',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.webmanifest': 'application/manifest+json',
  '.map': 'application/json',
};

let dist = '';
let server: Server;
let origin = '';
const served: string[] = [];

test.beforeAll(async () => {
  dist = mkdtempSync(join(tmpdir(), 'rumbo-dist-'));
  execFileSync(process.execPath, [join(REPO_ROOT, 'node_modules', 'vite', 'bin', 'vite.js'), 'build', '--outDir', dist, '--emptyOutDir', '--logLevel', 'warn'], {
    cwd: REPO_ROOT,
    stdio: 'pipe',
    timeout: 180_000,
  });
  server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname);
    served.push(path);
    if (!path.startsWith(SUB_PATH)) {
      res.writeHead(404).end('not under the sub-path');
      return;
    }
    const rel = normalize(path.slice(SUB_PATH.length) || 'index.html');
    const file = join(dist, rel === '.' ? 'index.html' : rel);
    if (!file.startsWith(dist) || !statSync(file, { throwIfNoEntry: false })?.isFile()) {
      res.writeHead(404).end('no such file');
      return;
    }
    res.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream' }).end(readFileSync(file));
  });
  await new Promise<void>((ok) => server.listen(0, '127.0.0.1', ok));
  origin = `http://127.0.0.1:${(server.address() as AddressInfo).port}`;
});

test.afterAll(async () => {
  await new Promise<void>((ok) => (server.listening ? server.close(() => ok()) : ok()));
  rmSync(dist, { recursive: true, force: true });
});

test('the build works from a sub-path, installs, and runs a mission offline', async ({ page, context }) => {
  test.setTimeout(240_000);
  await page.goto(origin + SUB_PATH);
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText(/Ready|Paused/);
  // The build's policy allows no inline style either (the dev server's CSS injection needs it).
  const policy = await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content');
  expect(policy).toContain("style-src 'self';");
  expect(policy).not.toContain('unsafe-inline');
  // Everything came from under the sub-path: the relative base works.
  expect(served.filter((p) => !p.startsWith(SUB_PATH))).toEqual([]);
  // Installable: a manifest with icons, and a service worker that has precached the build.
  const manifest = await page.evaluate(async () => {
    const href = document.querySelector('link[rel=manifest]')?.getAttribute('href');
    return href ? ((await (await fetch(href)).json()) as { name: string; start_url: string; icons: { sizes: string }[] }) : null;
  });
  expect(manifest?.name).toMatch(/rumbo/);
  expect(manifest?.icons.map((i) => i.sizes)).toEqual(expect.arrayContaining(['192x192', '512x512']));
  const scope = await page.evaluate(async () => (await navigator.serviceWorker.ready).scope);
  expect(scope).toBe(origin + SUB_PATH);
  await page.waitForFunction(() => navigator.serviceWorker.controller !== null);

  // No network at all: the browser is offline and the server is gone.
  await context.setOffline(true);
  await new Promise<void>((ok) => server.close(() => ok()));
  const before = served.length;
  await page.reload();
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText(/Ready|Paused/);
  await page.evaluate(() => localStorage.clear());

  // A mission on the seed floor, to its outcome, with the Pilot's worker from the cache.
  await page.getByText('max', { exact: true }).click();
  await page.getByRole('button', { name: 'Play' }).click();
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText('Goal reached', { timeout: 120_000 });
  expect(served.length).toBe(before);
});
