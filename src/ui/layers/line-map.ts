import { COLORS, type DrawContext, type Layer2D, px, setWorldTransform } from './draw-context.js';

/** The SLAM line map (the seed SLAM's segments, thesis 6.3), in the map frame. */
export const lineMapLayer: Layer2D = {
  id: 'line-map',
  label: 'Line map',
  defaultOn: true,
  draw(dc: DrawContext) {
    const l = dc.run.lines;
    if (l.length === 0) return;
    const { ctx } = dc;
    setWorldTransform(dc, dc.mapToWorld);
    ctx.strokeStyle = COLORS.lineMap;
    ctx.lineWidth = px(dc, 2);
    ctx.beginPath();
    for (let i = 0; i + 3 < l.length; i += 4) {
      ctx.moveTo(l[i]!, l[i + 1]!);
      ctx.lineTo(l[i + 2]!, l[i + 3]!);
    }
    ctx.stroke();
  },
};
