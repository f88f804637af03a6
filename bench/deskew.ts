/**
 * `rumbo bench deskew [--engines seed,grid] [--seeds 1] [--out-dir /tmp/rumbo-deskew-bench]`: issue 16's
 * measurement, as a new user would make it, through the command line:
 *
 *   rumbo sim --scene office --commands <30 × (drive 3 s at 0.25 m/s, turn in place 2.5 s at
 *   1.5 rad/s)> --seed S --log run.clf   (once with, once without motion distortion; S from
 *   --seeds, a comma-separated list: 1 is the issue's)
 *   rumbo slam --log run.clf --engine E --out poses.tsv;  rumbo eval --log run.clf --est poses.tsv
 *
 * A turn in place at 1.5 rad/s is 17° over one 0.2 s LDS revolution: without deskewing, the
 * first and the last beam of a scan see the same wall 17° apart. Rows for each engine with
 * its default deskewing and with it off (`--params '{"deskew": false}'`). Prints figures
 * (errors exact, ms per scan measured on a shared machine); never fails.
 */
import { execFileSync } from 'node:child_process';
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';

const CLI = join(dirname(fileURLToPath(import.meta.url)), '..', 'bin', 'rumbo.js');

/** The issue's open-loop drive: 30 × (3 s straight at 0.25 m/s, 2.5 s turning in place at 1.5 rad/s). */
function commands(wheelBase = 0.2): { t: number; left: number; right: number }[] {
  const out: { t: number; left: number; right: number }[] = [];
  const spin = (1.5 * wheelBase) / 2;
  let t = 0;
  for (let k = 0; k < 30; k++) {
    out.push({ t, left: 0.25, right: 0.25 });
    t += 3;
    out.push({ t, left: -spin, right: spin });
    t += 2.5;
  }
  out.push({ t, left: 0, right: 0 });
  return out;
}

function rumbo(args: string[]): string {
  return execFileSync(process.execPath, [CLI, ...args], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'], maxBuffer: 1 << 26 });
}

interface Scores {
  local: { trans: { mean: number }; rot: { mean: number } };
  revisit: { trans: { mean: number }; rot: { mean: number } };
  ate: { rmse: number };
}

export async function run(args: string[]): Promise<void> {
  const { values } = parseArgs({
    args,
    options: { engines: { type: 'string', default: 'seed,grid' }, seeds: { type: 'string', default: '1' }, 'out-dir': { type: 'string', default: '/tmp/rumbo-deskew-bench' } },
    strict: true,
  });
  const dir = values['out-dir']!;
  mkdirSync(dir, { recursive: true });
  const cmds = join(dir, 'commands.json');
  writeFileSync(cmds, JSON.stringify(commands()));
  const engines = values.engines!.split(',');
  const seeds = values.seeds!.split(',').map((s) => {
    const n = Number(s);
    if (!Number.isInteger(n)) throw new Error(`--seeds: expected integers separated by commas, got '${s}'`);
    return n;
  });
  process.stdout.write('Deskew: office, open loop, 30 × (3 s at 0.25 m/s, 2.5 s turning in place at 1.5 rad/s)\n');
  process.stdout.write('| seed | scans | engine | deskew | local | revisits | ATE RMSE | ms/scan |\n|---|---|---|---|---|---|---|---|\n');
  for (const seed of seeds) for (const distorted of [false, true]) {
    const log = join(dir, `office-s${seed}-${distorted ? 'distorted' : 'instant'}.clf`);
    rumbo(['sim', '--scene', 'office', '--commands', cmds, '--seed', String(seed), '--log', log, '--out', join(dir, 'sim.json'), '-q', distorted ? '--motion-distortion' : '--no-motion-distortion']);
    for (const engine of engines) {
      // Deskewing only does something to swept scans; without distortion one row per engine.
      const variants: [string, string][] = distorted ? [['on', '{}'], ['off', '{"deskew":false}']] : [['–', '{}']];
      for (const [label, params] of variants) {
        const poses = join(dir, `poses-s${seed}-${engine}-${distorted ? `d-${label}` : 'i'}.tsv`);
        const t0 = performance.now();
        rumbo(['slam', '--log', log, '--engine', engine, '--params', params, '--out', poses, '-q']);
        const wall = performance.now() - t0;
        const s = JSON.parse(rumbo(['eval', '--log', log, '--est', poses])) as Scores & { poses: number };
        const pair = (e: { trans: { mean: number }; rot: { mean: number } }): string => `${e.trans.mean.toFixed(4)} m, ${e.rot.mean.toFixed(2)}°`;
        process.stdout.write(
          `| ${seed} | ${distorted ? 'with motion distortion' : 'without'} | ${engine} | ${label} | ${pair(s.local)} | ${pair(s.revisit)} | ${s.ate.rmse.toFixed(4)} m | ${(wall / s.poses).toFixed(1)} |\n`,
        );
      }
    }
  }
  process.stdout.write(`(ms/scan: the whole \`rumbo slam\` process over the scans, start-up included, measured under load; logs in ${dir})\n`);
}
