import { COLORS, type DrawContext, type Layer2D, px, setWorldTransform } from './draw-context.js';
import type { Track } from '../run/run-state.js';

type Kind = 'truth' | 'odom' | 'est';

function drawTrack(dc: DrawContext, t: Track, color: string): void {
  const d = t.data;
  if (t.length < 6) return;
  const { ctx } = dc;
  ctx.strokeStyle = color;
  ctx.lineWidth = px(dc, 2);
  ctx.lineJoin = 'round';
  ctx.beginPath();
  ctx.moveTo(d[0]!, d[1]!);
  for (let i = 3; i + 1 < t.length; i += 3) ctx.lineTo(d[i]!, d[i + 1]!);
  ctx.stroke();
}

/**
 * A trajectory layer: true (world frame), odometry (odom frame, which starts at the start pose
 * like the map frame) or estimated (map frame). One factory, three toggles.
 */
function trajectoryLayer(kind: Kind, label: string, color: string, defaultOn: boolean): Layer2D {
  return {
    id: `traj-${kind}`,
    label,
    defaultOn,
    draw(dc: DrawContext) {
      const run = dc.run;
      setWorldTransform(dc, kind === 'truth' ? undefined : dc.mapToWorld);
      drawTrack(dc, kind === 'truth' ? run.truth : kind === 'odom' ? run.odom : run.est, color);
    },
  };
}

export const trueTrajectoryLayer = trajectoryLayer('truth', 'True trajectory', COLORS.truth, true);
export const odomTrajectoryLayer = trajectoryLayer('odom', 'Odometry trajectory', COLORS.odom, true);
export const estTrajectoryLayer = trajectoryLayer('est', 'Estimated trajectory', COLORS.est, true);
