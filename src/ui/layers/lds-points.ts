import { COLORS, type DrawContext, type Layer2D, px, setWorldTransform } from './draw-context.js';
import { sensorPose } from './sensor-pose.js';

/** The end points of the latest scan. */
export const ldsPointsLayer: Layer2D = {
  id: 'points',
  label: 'LDS points',
  defaultOn: true,
  draw(dc: DrawContext) {
    const scan = dc.run.scan;
    const pose = sensorPose(dc);
    if (!scan || !pose) return;
    const { ctx } = dc;
    setWorldTransform(dc, pose);
    ctx.fillStyle = COLORS.point;
    const s = px(dc, 3);
    for (let i = 0; i < scan.ranges.length; i++) {
      const r = scan.ranges[i]!;
      if (!Number.isFinite(r)) continue;
      const a = scan.angleMin + i * scan.angleIncrement;
      ctx.fillRect(r * Math.cos(a) - s / 2, r * Math.sin(a) - s / 2, s, s);
    }
  },
};
