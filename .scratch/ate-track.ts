import { loadLog } from '../bench/_grid-common.js';
import { GridSlam } from '../src/slam/grid/grid-slam.js';
import { absoluteTrajectoryError } from '../src/eval/index.js';
const log = await loadLog(process.argv[2]!);
const slam = new GridSlam(process.argv[3] ? JSON.parse(process.argv[3]) : {});
for (let i = 0; i < log.scans.length; i++) {
  const u = slam.update(log.scans[i]!, log.odometry[i]!);
  if (u.info.warning || (u.info.note && /re-local|wide|segment/.test(u.info.note as string))) console.log(`#${i} ${u.info.note ?? ''} ${u.info.warning ?? ''}`);
}
const traj = slam.trajectory();
// per-scan error after alignment
const a = absoluteTrajectoryError(traj, log.truth) as unknown as { rmse: number };
console.log('ATE', a.rmse.toFixed(3));
// rough: error vs index in windows of 40 using alignment of the first 100
const ate = (from: number, to: number) => (absoluteTrajectoryError(traj.slice(from, to), log.truth.slice(from, to)) as unknown as { rmse: number }).rmse.toFixed(3);
const out = [];
for (let k = 0; k + 80 <= traj.length; k += 40) out.push(`${k}-${k + 80}:${ate(k, k + 80)}`);
console.log(out.join(' '));
console.log('grow from 0:', [100, 150, 200, 250, 300, 350, 400, 440].map((n) => `${n}:${ate(0, n)}`).join(' '));
