import { COLORS, type DrawContext, type Layer2D, px, setWorldTransform } from './draw-context.js';

/** The planner's current path (map frame). */
export const plannedPathLayer: Layer2D = {
  id: 'path',
  label: 'Planned path',
  defaultOn: true,
  draw(dc: DrawContext) {
    const p = dc.run.path;
    if (!p || p.length < 4) return;
    const { ctx } = dc;
    setWorldTransform(dc, dc.mapToWorld);
    ctx.strokeStyle = COLORS.path;
    ctx.lineWidth = px(dc, 2);
    ctx.setLineDash([px(dc, 6), px(dc, 4)]);
    ctx.beginPath();
    ctx.moveTo(p[0]!, p[1]!);
    for (let i = 2; i + 1 < p.length; i += 2) ctx.lineTo(p[i]!, p[i + 1]!);
    ctx.stroke();
    ctx.setLineDash([]);
  },
};
