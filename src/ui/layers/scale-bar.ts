import { type DrawContext, type Layer2D, setScreenTransform } from './draw-context.js';

/** The longest 1-2-5 length [m] that fits in `maxPx` pixels. */
export function scaleBarLength(scalePxPerM: number, maxPx = 160): number {
  let best = 0.01;
  for (let e = -2; e <= 3; e++) for (const m of [1, 2, 5]) {
    const len = m * 10 ** e;
    if (len * scalePxPerM <= maxPx) best = len;
  }
  return best;
}

export function formatMetres(m: number): string {
  return m >= 1 ? `${Number(m.toFixed(2))} m` : `${Number((m * 100).toFixed(1))} cm`;
}

/** A scale bar in the lower-left corner. */
export const scaleBarLayer: Layer2D = {
  id: 'scale-bar',
  label: 'Scale bar',
  defaultOn: true,
  draw(dc: DrawContext) {
    const { ctx, view } = dc;
    setScreenTransform(dc);
    const len = scaleBarLength(view.scale);
    const w = len * view.scale;
    const x0 = 16;
    const y0 = view.height - 18;
    ctx.fillStyle = 'rgba(255,255,255,0.85)';
    ctx.fillRect(x0 - 6, y0 - 20, w + 60, 28);
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x0, y0 - 6);
    ctx.lineTo(x0, y0);
    ctx.lineTo(x0 + w, y0);
    ctx.lineTo(x0 + w, y0 - 6);
    ctx.stroke();
    ctx.fillStyle = '#111';
    ctx.font = '12px system-ui, sans-serif';
    ctx.textBaseline = 'bottom';
    ctx.fillText(formatMetres(len), x0 + w + 6, y0 + 2);
  },
};
