/**
 * `rumbo bench grid [--log F] [--params JSON]`: GridSlam throughput and peak memory over a
 * CARMEN log, loop closure included (default: fr079, 360 beams, corrupted with
 * `rumbo log corrupt --seed 1` defaults). The log is loaded first; only update() and the final
 * trajectory() are timed. Run it alone on a quiet core for honest figures, e.g.
 * `taskset -c 0 npx rumbo bench grid`. Prints figures; never passes or fails.
 */
import { parseArgs } from 'node:util';
import { GridSlam } from '../src/slam/grid/index.js';
import { corruptedPath, loadLog, runEngine } from './_grid-common.js';

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({ args, options: { log: { type: 'string' }, params: { type: 'string' } }, strict: true });
  const path = values.log ?? corruptedPath('freiburg-079');
  const params = values.params ? (JSON.parse(values.params) as Record<string, unknown>) : {};
  const log = await loadLog(path, path);
  const beams = log.scans[0]?.ranges.length ?? 0;
  const slam = new GridSlam(params);
  let engineBytes = 0;
  const rssBefore = process.memoryUsage().rss;
  const r = runEngine(slam, log, (i) => {
    if ((i & 255) === 0) engineBytes = Math.max(engineBytes, slam.memoryBytes());
  });
  engineBytes = Math.max(engineBytes, slam.memoryBytes());
  const s = r.score;
  const rt = log.duration / r.seconds;
  const out = [
    `GridSlam on ${path}`,
    `  ${log.scans.length} scans × ${beams} beams, log duration ${log.duration.toFixed(1)} s`,
    `  processed in ${r.seconds.toFixed(2)} s = ${(1000 * r.seconds / log.scans.length).toFixed(2)} ms/scan → ${rt.toFixed(1)}× real time (loop closure included)`,
    `  update() ms: median ${pct(r.elapsedMs, 0.5)}, p99 ${pct(r.elapsedMs, 0.99)}, max ${pct(r.elapsedMs, 1)} (closure searches and optimisation run inside some updates)`,
    `  peak RSS ${r.peakRssMB.toFixed(0)} MB (process, log loaded: ${(rssBefore / 2 ** 20).toFixed(0)} MB before the run); engine maps + caches ${(engineBytes / 2 ** 20).toFixed(1)} MB`,
    `  nodes ${String(r.info.nodes)}, submaps ${String(r.info.submaps)}, loop closures ${String(r.info.loopClosures)} (rejected ${String(r.info.rejectedClosures)}), corrected ${r.corrected}/${log.scans.length}`,
    `  local ${s.local.trans.mean.toFixed(4)} m ${s.local.rot.mean.toFixed(3)}°, revisit ${s.revisit.trans.mean.toFixed(4)} m ${s.revisit.rot.mean.toFixed(3)}°, ATE ${s.ate.rmse.toFixed(3)} m`,
  ];
  process.stdout.write(out.join('\n') + '\n');
}

function pct(v: number[], q: number): string {
  const s = [...v].sort((a, b) => a - b);
  return (s[Math.min(s.length - 1, Math.floor(q * (s.length - 1)))] ?? 0).toFixed(1);
}
