/**
 * The narrow set of `rumbo bench planners` (src/scene/narrow.ts): goals behind passages of
 * 0.5–0.8 m and of 0.45 m, and goals behind only 0.25 m gaps. Each seed is its own layout and
 * its own noise. The table says, per (scene, planner, slam): reached (or, for the closed rooms,
 * reported unreachable), runs with a collision, path / shortest path on the true map (mean and
 * worst over reached runs), simulated and wall time, and what the failures were.
 */
import { NARROW_SET, narrowScenario } from '../src/scene/narrow.js';
import { f, failures, groupRows, mean, success, type BenchScene, type RunRow } from './lib/planner-rows.js';

export function narrowBenchScenes(): BenchScene[] {
  return NARROW_SET.map((name) => {
    const first = narrowScenario(name)!;
    return {
      name,
      set: 'narrow' as const,
      scene: first.scene,
      reachable: first.reachable,
      sceneFor: (seed: number) => {
        const s = narrowScenario(`${name}:${seed}`)!;
        return { scene: s.scene, passageM: s.passageM };
      },
    };
  });
}

export function narrowTable(rows: RunRow[]): string {
  const groups = groupRows(rows);
  const out = [
    '| scene | planner | slam | runs | passages m | success | collision runs | path / shortest (mean, worst) | sim s | wall s | failures |',
    '|---|---|---|---|---|---|---|---|---|---|---|',
  ];
  for (const [k, rs] of groups) {
    const [scene, planner, slam] = k.split('|');
    const ok = rs.filter(success);
    const ratios = rs.filter((r) => r.outcome === 'reached' && r.shortestPathM).map((r) => r.pathLengthM / r.shortestPathM!);
    const widths = rs.map((r) => r.passageM ?? NaN);
    const range = `${f(Math.min(...widths))}–${f(Math.max(...widths))}`;
    out.push(
      `| ${scene} | ${planner} | ${slam} | ${rs.length} | ${Math.min(...widths) === Math.max(...widths) ? f(widths[0]!) : range} | ${f((100 * ok.length) / rs.length, 0)} % | ${rs.filter((r) => r.collisions > 0).length} | ${f(mean(ratios))}, ${f(ratios.length ? Math.max(...ratios) : NaN)} | ${f(mean(rs.map((r) => r.simSeconds)), 1)} | ${f(mean(rs.map((r) => r.wallSeconds)), 2)} | ${failures(rs)} |`,
    );
  }
  return out.join('\n');
}
