import { COLORS, type DrawContext, type Layer2D, px, setWorldTransform } from './draw-context.js';

/** The scene's true walls (the simulator's world); selected walls in orange. */
export const wallsLayer: Layer2D = {
  id: 'walls',
  label: 'True walls',
  defaultOn: true,
  draw(dc: DrawContext) {
    const { ctx, scene, selection } = dc;
    setWorldTransform(dc);
    ctx.lineCap = 'round';
    ctx.lineWidth = px(dc, 3);
    ctx.strokeStyle = COLORS.wall;
    ctx.beginPath();
    scene.walls.forEach((w, i) => {
      if (selection.has(i)) return;
      ctx.moveTo(w[0], w[1]);
      ctx.lineTo(w[2], w[3]);
    });
    ctx.stroke();
    if (selection.size > 0) {
      ctx.strokeStyle = COLORS.wallSelected;
      ctx.lineWidth = px(dc, 5);
      ctx.beginPath();
      for (const i of selection) {
        const w = scene.walls[i];
        if (!w) continue;
        ctx.moveTo(w[0], w[1]);
        ctx.lineTo(w[2], w[3]);
      }
      ctx.stroke();
    }
  },
};
