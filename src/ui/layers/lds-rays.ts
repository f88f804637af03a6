import { COLORS, type DrawContext, type Layer2D, px, setWorldTransform } from './draw-context.js';
import { sensorPose } from './sensor-pose.js';

/** The LDS beams of the latest scan, from the sensor to each return. */
export const ldsRaysLayer: Layer2D = {
  id: 'rays',
  label: 'LDS rays',
  defaultOn: false,
  draw(dc: DrawContext) {
    const scan = dc.run.scan;
    const pose = sensorPose(dc);
    if (!scan || !pose) return;
    const { ctx } = dc;
    setWorldTransform(dc, pose);
    ctx.strokeStyle = COLORS.ray;
    ctx.lineWidth = px(dc, 1);
    ctx.beginPath();
    for (let i = 0; i < scan.ranges.length; i++) {
      const r = scan.ranges[i]!;
      if (!Number.isFinite(r)) continue;
      const a = scan.angleMin + i * scan.angleIncrement;
      ctx.moveTo(0, 0);
      ctx.lineTo(r * Math.cos(a), r * Math.sin(a));
    }
    ctx.stroke();
  },
};
