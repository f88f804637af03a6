import { compose, type Pose2 } from '../../core/pose.js';
import { type DrawContext, type Layer2D, px, setWorldTransform } from './draw-context.js';

/** A robot body: circle with its x axis (red, forward) and y axis (green, left), REP-103. */
export function drawRobotBody(dc: DrawContext, pose: Pose2, radius: number, fill: string, dashed: boolean): void {
  const { ctx } = dc;
  setWorldTransform(dc, pose);
  ctx.beginPath();
  ctx.arc(0, 0, radius, 0, 2 * Math.PI);
  ctx.fillStyle = fill;
  ctx.fill();
  ctx.lineWidth = px(dc, 2);
  ctx.strokeStyle = '#1f2a37';
  if (dashed) ctx.setLineDash([px(dc, 4), px(dc, 3)]);
  ctx.stroke();
  ctx.setLineDash([]);
  ctx.lineWidth = px(dc, 2.5);
  ctx.strokeStyle = '#e03131';
  ctx.beginPath();
  ctx.moveTo(0, 0);
  ctx.lineTo(radius * 1.4, 0);
  ctx.stroke();
  ctx.strokeStyle = '#2f9e44';
  ctx.beginPath();
  ctx.moveTo(0, 0);
  ctx.lineTo(0, radius);
  ctx.stroke();
}

/** The robot: solid where it truly is (simulator), dashed where SLAM thinks it is. */
export const robotLayer: Layer2D = {
  id: 'robot',
  label: 'Robot',
  defaultOn: true,
  draw(dc: DrawContext) {
    const r = dc.scene.robot.bodyRadius;
    const run = dc.run;
    const est = run.estPose ? compose(dc.mapToWorld, run.estPose) : null;
    if (run.truePose) drawRobotBody(dc, run.truePose, r, 'rgba(47, 158, 68, 0.25)', false);
    if (est) drawRobotBody(dc, est, r, run.truePose ? 'rgba(25, 113, 194, 0.12)' : 'rgba(25, 113, 194, 0.3)', !!run.truePose);
    if (!run.truePose && !est && !dc.replay) drawRobotBody(dc, dc.scene.start, r, 'rgba(11, 114, 133, 0.15)', true);
  },
};
