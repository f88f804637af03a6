import { type DrawContext, px, setScreenTransform, setWorldTransform } from '../layers/draw-context.js';
import { formatMetres } from '../layers/scale-bar.js';

/** Draws the editor's transient shapes: polyline in progress, snap ring, measurement, selection box. */
export function drawOverlay(dc: DrawContext): void {
  const { ctx, overlay: o } = dc;
  setWorldTransform(dc);
  if (o.polyline.length > 0) {
    ctx.strokeStyle = '#e8590c';
    ctx.lineWidth = px(dc, 3);
    ctx.setLineDash([px(dc, 6), px(dc, 4)]);
    ctx.beginPath();
    ctx.moveTo(o.polyline[0]!.x, o.polyline[0]!.y);
    for (const p of o.polyline.slice(1)) ctx.lineTo(p.x, p.y);
    if (o.cursor) ctx.lineTo(o.cursor.x, o.cursor.y);
    ctx.stroke();
    ctx.setLineDash([]);
  }
  if (o.cursor) {
    ctx.strokeStyle = o.snapKind === 'end' ? '#e8590c' : 'rgba(0,0,0,0.45)';
    ctx.lineWidth = px(dc, 1.5);
    ctx.beginPath();
    ctx.arc(o.cursor.x, o.cursor.y, px(dc, o.snapKind === 'end' ? 7 : 3), 0, 2 * Math.PI);
    ctx.stroke();
  }
  if (o.measure.length > 0) {
    const a = o.measure[0]!;
    const b = o.measure[1] ?? o.cursor;
    ctx.strokeStyle = '#0b7285';
    ctx.fillStyle = '#0b7285';
    ctx.lineWidth = px(dc, 2);
    ctx.beginPath();
    ctx.arc(a.x, a.y, px(dc, 3), 0, 2 * Math.PI);
    ctx.fill();
    if (b) {
      ctx.beginPath();
      ctx.moveTo(a.x, a.y);
      ctx.lineTo(b.x, b.y);
      ctx.stroke();
      const d = Math.hypot(b.x - a.x, b.y - a.y);
      const s = dc.view.toScreen((a.x + b.x) / 2, (a.y + b.y) / 2);
      setScreenTransform(dc);
      ctx.font = 'bold 13px system-ui, sans-serif';
      const text = d >= 1 ? `${d.toFixed(3)} m` : formatMetres(d);
      const w = ctx.measureText(text).width;
      ctx.fillStyle = 'rgba(255,255,255,0.9)';
      ctx.fillRect(s.x + 8, s.y - 22, w + 8, 18);
      ctx.fillStyle = '#0b7285';
      ctx.fillText(text, s.x + 12, s.y - 8);
      setWorldTransform(dc);
    }
  }
  if (o.box) {
    const [a, b] = o.box;
    ctx.strokeStyle = '#1971c2';
    ctx.fillStyle = 'rgba(25,113,194,0.08)';
    ctx.lineWidth = px(dc, 1);
    ctx.beginPath();
    ctx.rect(Math.min(a.x, b.x), Math.min(a.y, b.y), Math.abs(b.x - a.x), Math.abs(b.y - a.y));
    ctx.fill();
    ctx.stroke();
  }
}
