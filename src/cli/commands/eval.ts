import { MAX_TRAJECTORY_FILE_BYTES } from '../../core/limits.js';
import type { Pose2 } from '../../core/pose.js';
import { CliError } from '../errors.js';
import { collectLogTrajectories } from '../../io/carmen/trajectory.js';
import { FileReadError, readBoundedFile } from '../../io/files/node.js';
import { LENIENT_HELP, LENIENT_OPTION, LogInput } from '../log-input.js';
import { scoreTrajectory } from '../../eval/index.js';
import { parsePosesTsv } from '../../eval/poses-tsv.js';
import { detectTrajectoryFormat, parseTum } from '../../io/tum/index.js';
import { numberOption, parseOptions } from '../options.js';

export const HELP = `usage: rumbo eval --log <log with TRUEPOS> --est <poses | odometry> [--min-gap 100] [--max-dist 2] [--lenient]

Scores a trajectory against the TRUEPOS lines of a log (write them with 'rumbo log corrupt').
--est poses       one pose per scan in log order, as 'rumbo slam --out' writes it, in either format
                  (told apart by the field count of the first data line; '#' lines ignored):
                  rumbo TSV 'index stamp x y theta' or TUM 'timestamp tx ty tz qx qy qz qw'
--est odometry    score the log's own laser poses (the odometry SLAM starts from)
Prints JSON: local (consecutive scans) and revisit (scans ≥ --min-gap apart whose true poses are
within --max-dist m) relative-motion errors after Kümmerle et al. 2009, translation [m] and
rotation [deg], mean and std; ate: RMSE [m] of positions after the best rigid alignment.
Every pose must be finite (a nan or inf in --est or the log is refused with its line).
${LENIENT_HELP}`;

export async function run(args: string[]): Promise<number> {
  const { values } = parseOptions(args, {
    log: { type: 'string' },
    est: { type: 'string' },
    'min-gap': { type: 'string' },
    'max-dist': { type: 'string' },
    ...LENIENT_OPTION,
  });
  if (values.help) {
    process.stdout.write(HELP + '\n');
    return 0;
  }
  if (!values.log) throw new CliError('--log <log with TRUEPOS> is required');
  if (!values.est) throw new CliError("--est <poses.tsv> (or 'odometry') is required");
  const minIndexGap = numberOption(values['min-gap'], 'min-gap', 100, { integer: true, above: 0 });
  const maxDistanceM = numberOption(values['max-dist'], 'max-dist', 2, { above: 0 });

  const input = new LogInput(values.log, { lenient: values.lenient ?? false });
  let log;
  try {
    log = await collectLogTrajectories(input.entries());
  } catch (e) {
    if (e instanceof CliError) throw e;
    throw new CliError(`${values.log}: ${(e as Error).message}`);
  }
  for (const w of input.finish()) process.stderr.write(`rumbo eval: ${w}\n`);
  if (!log.truth) throw new CliError(`${values.log}: no TRUEPOS lines (make a log with them: rumbo log corrupt)`);

  let est: Pose2[];
  if (values.est === 'odometry') {
    est = log.odometry;
  } else {
    let rows: { stamp: number; pose: Pose2 }[];
    try {
      const text = readBoundedFile(values.est, MAX_TRAJECTORY_FILE_BYTES, 'a trajectory file').toString('utf8');
      rows = detectTrajectoryFormat(text) === 'tum' ? parseTum(text) : parsePosesTsv(text);
    } catch (e) {
      if (e instanceof FileReadError) throw new CliError(e.message);
      throw new CliError(`${values.est}: ${(e as Error).message}`);
    }
    if (rows.length !== log.stamps.length) {
      throw new CliError(`${values.est}: ${rows.length} poses, but ${values.log} has ${log.stamps.length} scans (need one pose per scan, in log order)`);
    }
    for (let i = 0; i < rows.length; i++) {
      if (Math.abs(rows[i]!.stamp - log.stamps[i]!) > 1e-3) {
        throw new CliError(`${values.est}: pose ${i} has stamp ${rows[i]!.stamp} but scan ${i} (line ${log.lines[i]}) has ${log.stamps[i]}`);
      }
    }
    est = rows.map((r) => r.pose);
  }
  const s = scoreTrajectory(est, log.truth, { minIndexGap, maxDistanceM });
  const r = (x: number, d = 4): number => Number(x.toFixed(d));
  const rel = (e: typeof s.local) => ({
    trans: { mean: r(e.trans.mean, 4), std: r(e.trans.std, 4) },
    rot: { mean: r(e.rot.mean, 3), std: r(e.rot.std, 3) },
    count: e.count,
  });
  const out = {
    log: values.log,
    est: values.est,
    poses: s.poses,
    units: { trans: 'm', rot: 'deg', ate: 'm' },
    local: rel(s.local),
    revisit: rel(s.revisit),
    ate: { rmse: r(s.ate.rmse), mean: r(s.ate.mean), max: r(s.ate.max) },
  };
  // A metric over no pairs is null (NaN); over some, it must be a number: finite poses far apart
  // (1e200 m) could still overflow the sums, and no figure is better than a wrong one.
  const scored = [s.local, s.revisit].flatMap((e) => (e.count > 0 ? [e.trans.mean, e.rot.mean] : []));
  if (s.poses > 0) scored.push(s.ate.rmse);
  if (!scored.every(Number.isFinite)) throw new CliError(`${values.est}: the errors are not finite numbers (poses too far apart to score)`);
  process.stdout.write(JSON.stringify(out, null, 2) + '\n');
  return 0;
}

