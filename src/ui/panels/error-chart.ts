import type { Track } from '../run/run-state.js';

/** The error axis spans at least this much [m]: centimetre noise does not fill the chart. */
export const MIN_ERROR_AXIS_M = 0.05;
/** The smallest chart drawn [CSS px], however the panel is squeezed. */
const MIN_WIDTH_PX = 50;
const MIN_HEIGHT_PX = 40;
/** Room for the axis labels [CSS px]: left of the error axis, under the time axis. */
const LABEL_LEFT_PX = 34;
const LABEL_BOTTOM_PX = 14;

/** The pose error [m] over time [s], redrawn only when new points arrived. */
export class ErrorChart {
  private drawnLength = -1;
  private drawnWidth = 0;

  constructor(private readonly canvas: HTMLCanvasElement) {}

  draw(times: Track, errors: Track): void {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(MIN_WIDTH_PX, this.canvas.clientWidth);
    const h = Math.max(MIN_HEIGHT_PX, this.canvas.clientHeight);
    if (errors.length === this.drawnLength && w === this.drawnWidth) return;
    this.drawnLength = errors.length;
    this.drawnWidth = w;
    if (this.canvas.width !== Math.round(w * dpr)) {
      this.canvas.width = Math.round(w * dpr);
      this.canvas.height = Math.round(h * dpr);
    }
    const ctx = this.canvas.getContext('2d');
    if (!ctx) return;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, w, h);
    ctx.font = '10px system-ui, sans-serif';
    ctx.fillStyle = '#6b7280';
    const n = errors.length;
    let maxE = MIN_ERROR_AXIS_M;
    for (let i = 0; i < n; i++) {
      const e = errors.data[i]!;
      if (Number.isFinite(e) && e > maxE) maxE = e;
    }
    const t0 = n > 0 ? times.data[0]! : 0;
    const t1 = n > 0 ? Math.max(times.data[n - 1]!, t0 + 1) : 1;
    const L = LABEL_LEFT_PX;
    const B = h - LABEL_BOTTOM_PX;
    ctx.strokeStyle = '#d9dde3';
    ctx.beginPath();
    ctx.moveTo(L, 4);
    ctx.lineTo(L, B);
    ctx.lineTo(w - 4, B);
    ctx.stroke();
    ctx.fillText(`${maxE.toFixed(2)} m`, 0, 12);
    ctx.fillText('0', L - 10, B);
    ctx.fillText(`${(t1 - t0).toFixed(0)} s`, w - 30, h - 2);
    ctx.fillText('pose error', L + 6, 12);
    if (n < 2) return;
    ctx.strokeStyle = '#1971c2';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    let started = false;
    const step = Math.max(1, Math.floor(n / (w * 2)));
    for (let i = 0; i < n; i += step) {
      const e = errors.data[i]!;
      if (!Number.isFinite(e)) continue;
      const x = L + ((times.data[i]! - t0) / (t1 - t0)) * (w - 4 - L);
      const y = B - (e / maxE) * (B - 4);
      if (!started) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
      started = true;
    }
    ctx.stroke();
  }

  invalidate(): void {
    this.drawnLength = -1;
  }
}
