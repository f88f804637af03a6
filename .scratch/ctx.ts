import { loadLog } from '../bench/_grid-common.js';
import { GridSlam } from '../src/slam/grid/grid-slam.js';
import { between, compose, inverse } from '../src/core/pose.js';
const [path, from, to] = [process.argv[2]!, Number(process.argv[3]), Number(process.argv[4])];
const log = await loadLog(path);
const slam = new GridSlam(process.argv[5] ? JSON.parse(process.argv[5]) : {});
const t0 = log.truth[0]!;
for (let i = 0; i < log.scans.length && i <= to; i++) {
  const u = slam.update(log.scans[i]!, log.odometry[i]!);
  if (i < from) continue;
  const tr = compose(inverse(t0), log.truth[i]!);
  const e = between(tr, u.pose);
  const dod = i > 0 ? between(log.odometry[i - 1]!.pose, log.odometry[i]!.pose) : { x: 0, y: 0, theta: 0 };
  console.log(`#${i} abs err ${Math.hypot(e.x, e.y).toFixed(2)} m ${(e.theta * 57.3).toFixed(1)}° odo ${Math.hypot(dod.x, dod.y).toFixed(2)} ${(dod.theta * 57.3).toFixed(0)}° dt ${(log.scans[i]!.stamp - (log.scans[i - 1]?.stamp ?? 0)).toFixed(2)} | ${u.info.corrected ? 'C' : '-'} ${(u.info.score as number).toFixed(2)} ${u.info.hypothesis} ${u.info.note ?? ''} ${u.info.warning ?? ''}`);
}
