import { MAX_CAPTURE_BYTES } from '../../core/limits.js';
import { FileReadError, readBoundedFile } from '../../io/files/node.js';
import { CliError } from '../errors.js';
import { checkOutputs, writeOutput } from '../output.js';
import { parseOptions } from '../options.js';
import { decodeCapture } from '../../serial/xv11/capture.js';
import type { Revolution } from '../../serial/xv11/revolution.js';

export const HELP = `usage: rumbo lds decode <capture> [--scans out.jsonl] [--direction cw|ccw] [--mount-yaw DEG]

Decodes a raw LDS byte capture (XV-11 frames as the sensor's UART sends them at 115200 8N1,
garbage allowed) and prints a summary; its last line is JSON with packets, checksumErrors,
skippedBytes, revolutions, rpmMedian, readings, invalidReadings.
  --scans FILE      also write one JSON scan per revolution (ranges in m, null = no return;
                    stamp and timeIncrement on a clock of 450 frames a second: a capture has no times)
  --direction D     the sensor's rotation seen from above: cw (XV-11, default) or ccw
  --mount-yaw DEG   yaw of the sensor's degree 0 in the robot frame [deg], default 0`;

export async function run(args: string[]): Promise<number> {
  const { values, positionals } = parseOptions(
    args,
    {
      scans: { type: 'string' },
      direction: { type: 'string', default: 'cw' },
      'mount-yaw': { type: 'string', default: '0' },
    },
    true,
  );
  if (values.help) {
    process.stdout.write(HELP + '\n');
    return 0;
  }
  const [sub, file, ...extra] = positionals;
  if (sub !== 'decode') throw new CliError(sub ? `unknown subcommand '${sub}' (expected: decode)\n${HELP}` : HELP);
  if (!file) throw new CliError('decode: missing <capture> file');
  if (extra.length > 0) throw new CliError(`decode: unexpected argument '${extra[0]}'`);
  const direction = values.direction;
  if (direction !== 'cw' && direction !== 'ccw') throw new CliError(`--direction: expected cw or ccw, got '${direction}'`);
  const yawDeg = Number(values['mount-yaw']);
  if (!Number.isFinite(yawDeg)) throw new CliError(`--mount-yaw: expected degrees, got '${values['mount-yaw']}'`);
  if (values.scans !== undefined) checkOutputs([{ option: '--scans', path: values.scans }], file === '-' ? [] : [{ option: '<capture>', path: file }]);

  let bytes: Uint8Array;
  try {
    bytes = new Uint8Array(readBoundedFile(file, MAX_CAPTURE_BYTES, 'an LDS capture'));
  } catch (e) {
    if (e instanceof FileReadError) throw new CliError(e.message);
    throw e;
  }
  const lines: string[] = [];
  const onRev = values.scans
    ? (rev: Revolution): void => {
        const s = rev.scan;
        lines.push(
          JSON.stringify({
            stamp: s.stamp,
            angleMin: s.angleMin,
            angleIncrement: s.angleIncrement,
            rangeMin: s.rangeMin,
            rangeMax: s.rangeMax,
            timeIncrement: s.timeIncrement ?? 0,
            scanTime: s.scanTime ?? 0,
            rpm: Math.round(rev.rpm * 100) / 100,
            frames: rev.frames,
            ranges: Array.from(s.ranges, (r) => (Number.isFinite(r) ? Math.round(r * 1000) / 1000 : null)),
          }),
        );
      }
    : undefined;
  const sum = decodeCapture(bytes, onRev, { direction, mountYaw: (yawDeg * Math.PI) / 180 });
  if (values.scans) writeOutput(values.scans, lines.length ? lines.join('\n') + '\n' : '', 'the scans');

  const out = process.stdout;
  out.write(`${file}: ${sum.bytes} bytes\n`);
  out.write(`  frames      ${sum.packets} valid, ${sum.checksumErrors} checksum failures, ${sum.skippedBytes} bytes skipped` + (sum.pendingBytes ? `, ${sum.pendingBytes} bytes of a cut frame at the end` : '') + '\n');
  out.write(`  turns       ${sum.revolutions}` + (sum.droppedRevolutions ? ` (+${sum.droppedRevolutions} fragments of < 45 frames not counted)` : '') + '\n');
  out.write(`  speed       ${Number.isFinite(sum.rpmMedian) ? sum.rpmMedian.toFixed(2) + ' rpm median' : 'n/a'}\n`);
  out.write(`  readings    ${sum.readings} valid, ${sum.invalidReadings} invalid or out of range\n`);
  if (values.scans) out.write(`  scans       ${lines.length} written to ${values.scans}\n`);
  out.write(JSON.stringify(sum.json) + '\n');
  if (sum.packets === 0) {
    process.stderr.write(`rumbo lds: ${file}: no valid XV-11 frame found (expected the raw 115200-baud byte stream of the LDS)\n`);
    return 1;
  }
  return 0;
}
