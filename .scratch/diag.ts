// Per-scan diagnostics: GridSlam over a fault log, local error per relation with notes.
import { loadLog } from '../bench/_grid-common.js';
import { GridSlam } from '../src/slam/grid/grid-slam.js';
import { between, type Pose2 } from '../src/core/pose.js';
import { scoreTrajectory } from '../src/eval/index.js';
const path = process.argv[2]!;
const params = process.argv[3] ? JSON.parse(process.argv[3]) : {};
const log = await loadLog(path);
const slam = new GridSlam(params);
const live: Pose2[] = [];
const notes: string[] = [];
for (let i = 0; i < log.scans.length; i++) {
  const u = slam.update(log.scans[i]!, log.odometry[i]!);
  live.push(u.pose);
  notes.push(`${u.info.corrected ? 'C' : '-'} s=${(u.info.score as number).toFixed(2)} ${u.info.note ?? ''} ${u.info.warning ?? ''}`);
}
const traj = slam.trajectory();
const s = scoreTrajectory(traj, log.truth);
console.log(`local ${s.local.trans.mean.toFixed(4)} m ${s.local.rot.mean.toFixed(3)}° revisit ${s.revisit.trans.mean.toFixed(4)} m ${s.revisit.rot.mean.toFixed(3)}° ATE ${s.ate.rmse.toFixed(3)}`);
const show = Number(process.env.SHOW ?? 15);
const errs: [number, number, number][] = [];
for (let i = 1; i < traj.length; i++) {
  const de = between(traj[i - 1]!, traj[i]!), dt = between(log.truth[i - 1]!, log.truth[i]!), dod = between(log.odometry[i - 1]!.pose, log.odometry[i]!.pose);
  errs.push([i, Math.hypot(de.x - dt.x, de.y - dt.y), Math.abs(((de.theta - dt.theta + 3 * Math.PI) % (2 * Math.PI)) - Math.PI) * 57.3]);
  void dod;
}
errs.sort((a, b) => b[1] - a[1]);
for (const [i, e, r] of errs.slice(0, show)) {
  const dt = between(log.truth[i - 1]!, log.truth[i]!), dod = between(log.odometry[i - 1]!.pose, log.odometry[i]!.pose);
  console.log(`#${i} final err ${e.toFixed(3)} m ${r.toFixed(1)}° | true step ${Math.hypot(dt.x, dt.y).toFixed(2)} m ${(dt.theta * 57.3).toFixed(0)}° odo step ${Math.hypot(dod.x, dod.y).toFixed(2)} m ${(dod.theta * 57.3).toFixed(0)}° | ${notes[i]}`);
}
console.log('odometry error rates', JSON.stringify((slam as unknown as { predictor: { error: { rateT: number; rateR: number; learnt: number } } }).predictor.error));
console.log('closures', slam.loopEdges().length, JSON.stringify(slam.closureStats));
