/**
 * `rumbo bench grid-errors [--dataset aces] [--params '{...}']`: where GridSlam's local
 * (consecutive-scan) error comes from. Prints the error distribution (percentiles, share of
 * the mean carried by the worst relations) and the worst relations with their match info.
 */
import { parseArgs } from 'node:util';
import { angleDiff } from '../src/core/angle.js';
import { between, type Pose2 } from '../src/core/pose.js';
import { scoreTrajectory } from '../src/eval/index.js';
import { GridSlam } from '../src/slam/grid/index.js';
import { corruptedPath, loadLog, type Dataset } from './_grid-common.js';

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({ args, options: { dataset: { type: 'string', default: 'aces' }, params: { type: 'string', default: '{}' }, worst: { type: 'string', default: '15' }, 'truth-odom': { type: 'boolean', default: false }, seed: { type: 'string', default: '1' } }, strict: true });
  const log = await loadLog(corruptedPath(values.dataset as Dataset, undefined, Number(values.seed)), values.dataset);
  if (values['truth-odom']) log.odometry = log.odometry.map((o, i) => ({ ...o, pose: log.truth[i]! }));
  const engine = new GridSlam(JSON.parse(values.params!) as Record<string, unknown>);
  const infos: Record<string, unknown>[] = [];
  const live: Pose2[] = [];
  for (let i = 0; i < log.scans.length; i++) {
    const u = engine.update(log.scans[i]!, log.odometry[i]!);
    infos.push(u.info);
    live.push(u.pose);
  }
  const est = engine.trajectory();
  const sc = scoreTrajectory(est, log.truth);
  console.log(`score: local ${sc.local.trans.mean.toFixed(4)} m ${sc.local.rot.mean.toFixed(3)}° revisit ${sc.revisit.trans.mean.toFixed(4)} m ${sc.revisit.rot.mean.toFixed(3)}° ATE ${sc.ate.rmse.toFixed(3)} m`);
  const rel = (p: readonly Pose2[], i: number): { t: number; r: number } => {
    const de = between(p[i]!, p[i + 1]!);
    const dt = between(log.truth[i]!, log.truth[i + 1]!);
    return { t: Math.hypot(de.x - dt.x, de.y - dt.y), r: Math.abs(angleDiff(de.theta, dt.theta)) * 180 / Math.PI };
  };
  const rows = [];
  for (let i = 0; i + 1 < est.length; i++) {
    const f = rel(est, i), l = rel(live, i), o = rel(log.odometry.map((x) => x.pose), i);
    const st = between(log.truth[i]!, log.truth[i + 1]!);
    rows.push({ i, t: f.t, r: f.r, lt: l.t, lr: l.r, ot: o.t, step: Math.hypot(st.x, st.y), turn: Math.abs(st.theta) * 180 / Math.PI, info: infos[i + 1]! });
  }
  const ts = rows.map((r) => r.t).sort((a, b) => a - b);
  const mean = (a: number[]): number => a.reduce((s, x) => s + x, 0) / a.length;
  const pct = (p: number): number => ts[Math.min(ts.length - 1, Math.floor(p * ts.length))]!;
  console.log(`${values.dataset}: ${rows.length} relations; final mean ${mean(ts).toFixed(4)} m, live mean ${mean(rows.map((r) => r.lt)).toFixed(4)} m, odometry ${mean(rows.map((r) => r.ot)).toFixed(4)} m; rot final ${mean(rows.map((r) => r.r)).toFixed(3)}° live ${mean(rows.map((r) => r.lr)).toFixed(3)}°`);
  console.log(`percentiles [m]: p50 ${pct(0.5).toFixed(4)} p75 ${pct(0.75).toFixed(4)} p90 ${pct(0.9).toFixed(4)} p95 ${pct(0.95).toFixed(4)} p99 ${pct(0.99).toFixed(4)} max ${ts[ts.length - 1]!.toFixed(4)}`);
  const total = ts.reduce((s, x) => s + x, 0);
  for (const k of [5, 10, 20, 44]) console.log(`worst ${k}: ${(100 * ts.slice(-k).reduce((s, x) => s + x, 0) / total).toFixed(1)} % of the sum; mean without them ${mean(ts.slice(0, -k)).toFixed(4)}`);
  rows.sort((a, b) => b.t - a.t);
  for (const r of rows.slice(0, Number(values.worst))) {
    const inf = r.info;
    console.log(`#${r.i}->${r.i + 1} final ${r.t.toFixed(3)} m ${r.r.toFixed(2)}° live ${r.lt.toFixed(3)} m ${r.lr.toFixed(2)}° odom ${r.ot.toFixed(3)} step ${r.step.toFixed(2)} m ${r.turn.toFixed(1)}° score ${Number(inf.score).toFixed(2)} ovl ${Number(inf.overlap).toFixed(2)} quick ${String(inf.quick)} node ${String(inf.nodeAdded)} ${inf.note ?? ''} ${inf.warning ?? ''}`);
  }
}
