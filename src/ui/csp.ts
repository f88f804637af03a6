/**
 * The app's Content-Security-Policy: only its own scripts, workers and styles run; no inline
 * script, no eval, no plugin, no foreign origin (the app works offline, so it never needs
 * one). vite.config.ts puts it in index.html as a <meta> (first in <head>), so it holds on any
 * static host. What each part is for:
 * - script-src 'self' 'wasm-unsafe-eval': the app's modules; the Virtual robot compiles the
 *   firmware's WebAssembly (that keyword allows wasm only, not JavaScript eval).
 * - worker-src 'self': the Pilot and map-import workers and the service worker (build).
 * - style-src 'self': the built CSS files. The dev server injects each CSS module as a <style>
 *   element from JavaScript, so in dev (only) inline styles are allowed; style *attributes*
 *   set from scripts (three.js and the canvas sizing use element.style) are never blocked.
 * - img-src data: blob:: canvas exports and icons; connect-src 'self': the service worker's
 *   and the log reader's fetches, and the dev server's hot-reload socket (same origin).
 */
export function contentSecurityPolicy(dev: boolean): string {
  return [
    "default-src 'self'",
    "script-src 'self' 'wasm-unsafe-eval'",
    "worker-src 'self'",
    `style-src 'self'${dev ? " 'unsafe-inline'" : ''}`,
    "img-src 'self' data: blob:",
    "font-src 'self'",
    "connect-src 'self'",
    "manifest-src 'self'",
    "object-src 'none'",
    "base-uri 'self'",
    "form-action 'self'",
  ].join('; ');
}
