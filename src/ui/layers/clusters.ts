import { CLUSTER_COLORS, type DrawContext, type Layer2D, px, setWorldTransform } from './draw-context.js';
import { sensorPose } from './sensor-pose.js';

/** The scan's points coloured by cluster (thesis figures 26–27: clustering by gap). */
export const clustersLayer: Layer2D = {
  id: 'clusters',
  label: 'Clusters',
  defaultOn: false,
  draw(dc: DrawContext) {
    const f = dc.run.features;
    const pose = sensorPose(dc);
    if (!f || !pose) return;
    const { ctx } = dc;
    setWorldTransform(dc, pose);
    const s = px(dc, 5);
    for (let k = 0; 2 * k + 1 < f.clusters.length; k++) {
      ctx.fillStyle = CLUSTER_COLORS[k % CLUSTER_COLORS.length]!;
      const a = f.clusters[2 * k]!;
      const b = f.clusters[2 * k + 1]!;
      for (let i = a; i < b; i++) {
        const x = f.points[2 * i];
        const y = f.points[2 * i + 1];
        if (x === undefined || y === undefined) break;
        ctx.fillRect(x - s / 2, y - s / 2, s, s);
      }
    }
  },
};
