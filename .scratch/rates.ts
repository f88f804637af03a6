import { loadLog } from '../bench/_grid-common.js';
import { GridSlam } from '../src/slam/grid/grid-slam.js';
const log = await loadLog(process.argv[2]!);
const slam = new GridSlam(process.argv[3] ? JSON.parse(process.argv[3]) : {});
const out: string[] = [];
for (let i = 0; i < log.scans.length; i++) {
  const u = slam.update(log.scans[i]!, log.odometry[i]!);
  const e = u.info.odometryError as { rotation: number };
  if (i % 10 === 0) out.push(`${i}:${e.rotation.toFixed(3)}`);
}
console.log(out.join(' '));
