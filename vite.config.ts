import { defineConfig } from 'vite';

// RUMBO_NO_HMR=1: no hot reload (a dev server for e2e runs while others edit the same tree;
// a reload in the middle of a test would restart the page).
const noHmr = Boolean(process.env.RUMBO_NO_HMR);

export default defineConfig({
  // Modules shared with Node (src/sim, src/slam, …) may read process.env for debugging knobs;
  // in the browser there is no process: they see an empty environment instead of crashing.
  define: { 'process.env': '{}' },
  server: { host: '127.0.0.1', port: 5173, ...(noHmr ? { hmr: false, watch: null } : {}) },
  worker: { format: 'es' },
  // three.js alone is ~560 kB minified; it loads only when the 3D tab opens.
  build: { target: 'es2022', sourcemap: true, chunkSizeWarningLimit: 700 },
});
