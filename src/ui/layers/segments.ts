import { type DrawContext, type Layer2D, px, setWorldTransform } from './draw-context.js';
import { sensorPose } from './sensor-pose.js';

/** Segments extracted from the latest scan by iterative end-point fit (thesis figures 28–30). */
export const segmentsLayer: Layer2D = {
  id: 'segments',
  label: 'Extracted segments',
  defaultOn: false,
  draw(dc: DrawContext) {
    const f = dc.run.features;
    const pose = sensorPose(dc);
    if (!f || !pose) return;
    const { ctx } = dc;
    setWorldTransform(dc, pose);
    ctx.strokeStyle = '#099268';
    ctx.lineWidth = px(dc, 3);
    ctx.beginPath();
    const s = f.segments;
    for (let i = 0; i + 3 < s.length; i += 4) {
      ctx.moveTo(s[i]!, s[i + 1]!);
      ctx.lineTo(s[i + 2]!, s[i + 3]!);
    }
    ctx.stroke();
    // End points as small squares: the split points of the fit.
    ctx.fillStyle = '#087f5b';
    const q = px(dc, 6);
    for (let i = 0; i + 3 < s.length; i += 4) {
      ctx.fillRect(s[i]! - q / 2, s[i + 1]! - q / 2, q, q);
      ctx.fillRect(s[i + 2]! - q / 2, s[i + 3]! - q / 2, q, q);
    }
  },
};
