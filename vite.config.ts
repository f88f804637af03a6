import { defineConfig, type Plugin } from 'vite';
import { VitePWA } from 'vite-plugin-pwa';
import { contentSecurityPolicy } from './src/ui/csp.js';

// RUMBO_NO_HMR=1: no hot reload (a dev server for e2e runs while others edit the same tree;
// a reload in the middle of a test would restart the page).
const noHmr = Boolean(process.env.RUMBO_NO_HMR);

export default defineConfig({
  // Relative URLs everywhere, so a build works from any sub-path (GitHub Pages style:
  // https://host/some/path/) and from a file server that knows nothing about rumbo.
  base: './',
  // Modules shared with Node (src/sim, src/slam, …) may read process.env for debugging knobs;
  // in the browser there is no process: they see an empty environment instead of crashing.
  define: { 'process.env': '{}' },
  server: { host: '127.0.0.1', port: 5173, ...(noHmr ? { hmr: false, watch: null } : {}) },
  worker: { format: 'es' },
  // Libraries only the workers import (the MCAP writer in the Pilot worker, the YAML reader in
  // the map import's): the dev server's dependency scan starts from index.html and does not
  // follow `new Worker(...)`, so without this it finds them on first use and reloads the page.
  optimizeDeps: { include: ['@mcap/core', '@foxglove/rosmsg', '@foxglove/rosmsg2-serialization', 'yaml'] },
  // three.js alone is ~560 kB minified; it loads only when the 3D tab opens.
  build: { target: 'es2022', sourcemap: true, chunkSizeWarningLimit: 700 },
  plugins: [
    csp(),
    // Installable and offline (a lab without network): a web app manifest and a Workbox
    // service worker that precaches the whole build (app, Pilot worker, lazy 3D chunk).
    // Only `vite build` gets it; the dev server (`npm start`) stays as it was.
    VitePWA({
      registerType: 'autoUpdate',
      injectRegister: 'script-defer',
      includeAssets: ['favicon.svg'],
      manifest: {
        name: 'rumbo — draw rooms, map them, drive',
        short_name: 'rumbo',
        description: 'Build, simulate and drive a small laser-scanning SLAM robot from a browser tab',
        start_url: '.',
        scope: '.',
        display: 'standalone',
        background_color: '#ffffff',
        theme_color: '#1971c2',
        icons: [
          { src: 'icon-192.png', sizes: '192x192', type: 'image/png' },
          { src: 'icon-512.png', sizes: '512x512', type: 'image/png' },
          { src: 'favicon.svg', sizes: 'any', type: 'image/svg+xml' },
        ],
      },
      workbox: {
        globPatterns: ['**/*.{js,css,html,svg,png,wasm,webmanifest}'],
        // The 3D chunk (three.js) is ~600 kB; the default 2 MiB cap leaves room, this makes it explicit.
        maximumFileSizeToCacheInBytes: 4 * 1024 * 1024,
        navigateFallback: 'index.html',
        cleanupOutdatedCaches: true,
        // A new build takes over at once and controls the open tab, so the first visit is
        // already offline-ready (no second load needed).
        clientsClaim: true,
        skipWaiting: true,
      },
    }),
  ],
});

/**
 * The Content-Security-Policy (src/ui/csp.ts says what it allows and why) as the first element
 * of <head>, in the dev server and in the build: a meta policy works on any static host.
 */
function csp(): Plugin {
  return {
    name: 'rumbo-csp',
    transformIndexHtml(_html, ctx) {
      return [{ tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: contentSecurityPolicy(ctx.server !== undefined) }, injectTo: 'head-prepend' }];
    },
  };
}
