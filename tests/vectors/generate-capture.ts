/**
 * Writes tests/vectors/xv11-capture.bin: a small real-format LDS byte capture, as the
 * sensor's UART would deliver it, made by the XV-11 encoder from a simulated seed-floor
 * run (the robot turning on the spot at the start pose), with the faults a real line
 * shows injected: garbage bursts, a bit flip, a cut frame, a frame gap. And
 * xv11-capture.json: what the TypeScript decoder counts on it, which the firmware's frame
 * sync must match (arduino/tests/test_xv11.cpp). Run: npx tsx tests/vectors/generate-capture.ts
 */
import { writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Rng } from '../../src/core/rng.js';
import { getPreset } from '../../src/scene/presets.js';
import { Simulator } from '../../src/sim/simulator.js';
import { encodeRevolution } from '../../src/serial/xv11/encoder.js';
import { decodeCapture } from '../../src/serial/xv11/capture.js';

const here = dirname(fileURLToPath(import.meta.url));
const scene = getPreset('seed-floor')!;
const sim = new Simulator(scene, { seed: 3 });
const rng = new Rng(11);
sim.setWheels({ left: -0.05, right: 0.05 });
const out: number[] = [];
const garbage = (n: number): void => {
  for (let i = 0; i < n; i++) out.push(rng.int(0, 255));
};
// Start mid-turn like a real capture: the first revolution is cut.
let first = true;
for (let rev = 0; rev < 5; rev++) {
  sim.advanceTo(sim.time + 0.2);
  const rpm = 300 + rng.uniform(-4, 4);
  const bytes = encodeRevolution(sim.scan(), rpm);
  for (let f = first ? 60 : 0; f < 90; f++) {
    const frame = bytes.slice(f * 22, f * 22 + 22);
    if (rev === 1 && f === 10) garbage(37); // a burst of line noise
    if (rev === 2 && f === 33) frame[9]! ^= 0x04; // one flipped bit: checksum failure
    if (rev === 3 && f === 50) {
      out.push(...frame.subarray(0, 9)); // a frame cut short (e.g. a UART overrun)
      continue;
    }
    if (rev === 4 && f >= 70 && f < 74) continue; // four frames lost
    out.push(...frame);
  }
  first = false;
}
garbage(5);
const capture = Uint8Array.from(out);
const summary = decodeCapture(capture);
writeFileSync(join(here, 'xv11-capture.bin'), capture);
const { packets, checksumErrors, skippedBytes, pendingBytes, revolutions, readings, invalidReadings } = summary;
writeFileSync(
  join(here, 'xv11-capture.json'),
  JSON.stringify({ bytes: capture.length, packets, checksumErrors, skippedBytes, pendingBytes, revolutions, readings, invalidReadings }) + '\n',
);
process.stderr.write(`wrote ${capture.length} bytes: ${JSON.stringify(summary.json)}\n`);
