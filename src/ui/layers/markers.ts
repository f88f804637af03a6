import { COLORS, type DrawContext, type Layer2D, px, setWorldTransform } from './draw-context.js';

/** The start pose (arrow) and the goal (flag-like target). */
export const markersLayer: Layer2D = {
  id: 'markers',
  label: 'Start and goal',
  defaultOn: true,
  draw(dc: DrawContext) {
    const { ctx, scene } = dc;
    if (dc.replay) return;
    const start = dc.overlay.startPreview ?? scene.start;
    setWorldTransform(dc, start);
    const a = px(dc, 18);
    ctx.strokeStyle = COLORS.start;
    ctx.fillStyle = COLORS.start;
    ctx.lineWidth = px(dc, 2);
    ctx.beginPath();
    ctx.arc(0, 0, px(dc, 6), 0, 2 * Math.PI);
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(0, 0);
    ctx.lineTo(a, 0);
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(a + px(dc, 6), 0);
    ctx.lineTo(a - px(dc, 2), px(dc, 5));
    ctx.lineTo(a - px(dc, 2), -px(dc, 5));
    ctx.closePath();
    ctx.fill();

    setWorldTransform(dc);
    const g = scene.goal;
    ctx.strokeStyle = COLORS.goal;
    ctx.lineWidth = px(dc, 2.5);
    for (const rad of [10, 5]) {
      ctx.beginPath();
      ctx.arc(g.x, g.y, px(dc, rad), 0, 2 * Math.PI);
      ctx.stroke();
    }
    ctx.fillStyle = COLORS.goal;
    ctx.beginPath();
    ctx.arc(g.x, g.y, px(dc, 2), 0, 2 * Math.PI);
    ctx.fill();
  },
};
