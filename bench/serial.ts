/**
 * `rumbo bench serial`: link and LDS decoding figures.
 * - XV-11 streaming decoder + revolution assembler: MB/s on clean frames and on a stream
 *   with 10 % garbage, against the LDS's real rate (450 frames/s = 9.9 kB/s).
 * - Link codec: LDS messages (3 frames) encoded and decoded per second.
 * - SerialRobot + VirtualDue over memory: simulated seconds per wall second (the whole
 *   byte path: encode, COBS, CRC, decode, assemble, odometry).
 * - Bytes on the wire per second of robot time (USB bandwidth need).
 * Prints figures; never passes or fails.
 */
import { Rng } from '../src/core/rng.js';
import { getPreset } from '../src/scene/presets.js';
import { encodeFrame, LinkDecoder } from '../src/serial/link/frame.js';
import { MsgType } from '../src/serial/link/messages.js';
import { SerialRobot, type Scheduler } from '../src/serial/serial-robot.js';
import { memoryTransportPair } from '../src/serial/transport.js';
import { VirtualDue } from '../src/serial/virtual-due.js';
import { Xv11Decoder } from '../src/serial/xv11/decoder.js';
import { encodeRevolution } from '../src/serial/xv11/encoder.js';
import { RevolutionAssembler } from '../src/serial/xv11/revolution.js';

const REPEATS = 3;

function best(fn: () => number): number {
  let b = Infinity;
  for (let i = 0; i < REPEATS; i++) {
    const t0 = performance.now();
    fn();
    b = Math.min(b, performance.now() - t0);
  }
  return b;
}

/** XV-11 streaming decoder + revolution assembler on clean bytes and with 10 % garbage. */
function benchDecoder(turn: Uint8Array, rng: Rng): void {
  const turns = 500;
  const clean = new Uint8Array(turn.length * turns);
  for (let i = 0; i < turns; i++) clean.set(turn, i * turn.length);
  const noisy: number[] = [];
  for (let i = 0; i < clean.length; i++) {
    noisy.push(clean[i]!);
    if (rng.chance(0.1)) noisy.push(rng.int(0, 255));
  }
  const noisyBytes = Uint8Array.from(noisy);
  const decodeMs = (bytes: Uint8Array): number =>
    best(() => {
      const asm = new RevolutionAssembler(() => {});
      const dec = new Xv11Decoder((f) => asm.push(f, 0));
      dec.push(bytes);
      return dec.stats.packets;
    });
  const cleanMs = decodeMs(clean);
  const noisyMs = decodeMs(noisyBytes);
  const mbps = (n: number, ms: number): string => ((n / 1e6) / (ms / 1000)).toFixed(1);
  process.stdout.write(`xv11 decode+assemble, clean:     ${mbps(clean.length, cleanMs)} MB/s (${((clean.length / 9900) / (cleanMs / 1000)).toFixed(0)}× the LDS's 9.9 kB/s)\n`);
  process.stdout.write(`xv11 decode+assemble, 10% noise: ${mbps(noisyBytes.length, noisyMs)} MB/s\n`);
}

/** The link codec on LDS messages of three frames. */
function benchLinkCodec(turn: Uint8Array): void {
  const frames = turn.subarray(0, 66);
  const n = 20000;
  let wire: Uint8Array = new Uint8Array(0);
  const encMs = best(() => {
    for (let i = 0; i < n; i++) wire = encodeFrame({ type: MsgType.LDS, deviceTimeUs: i, frames }, i & 0xffff);
    return 0;
  });
  const stream = new Uint8Array(wire.length * n);
  for (let i = 0; i < n; i++) stream.set(wire, i * wire.length);
  const decMs = best(() => {
    let c = 0;
    new LinkDecoder(() => c++).push(stream);
    return c;
  });
  process.stdout.write(`link LDS message (3 frames, ${wire.length} B on the wire): encode ${((n / encMs) * 1000).toFixed(0)}/s, decode ${((n / decMs) * 1000).toFixed(0)}/s (the device sends 150/s)\n`);
}

/** SerialRobot and VirtualDue over memory, the whole byte path, on a hand-driven clock. */
async function benchSerialRobot(): Promise<void> {
  const scene = getPreset('seed-floor')!;
  let now = 0;
  const timers: { fn: () => void; ms: number; next: number }[] = [];
  const sch: Scheduler = {
    now: () => now,
    setInterval: (fn, ms) => {
      const h = { fn, ms, next: now + ms };
      timers.push(h);
      return h;
    },
    clearInterval: () => {},
  };
  const [host, dev] = memoryTransportPair();
  let bytesToHost = 0;
  let bytesToDev = 0;
  const due = await VirtualDue.create(scene, (b) => {
    bytesToHost += b.length;
    dev.write(b);
  });
  dev.onData((b) => {
    bytesToDev += b.length;
    due.receive(b);
  });
  const robot = new SerialRobot(host, scene.robot, { scheduler: sch });
  robot.drive({ left: 0.2, right: 0.22 });
  const simSeconds = 60;
  const t0 = performance.now();
  for (let t = 0.01; t <= simSeconds + 1e-9; t += 0.01) {
    now = t * 1000;
    // Like a live Pilot: a command at every scan (5 Hz), or the host's watchdog stops the wheels.
    if (Math.round(t * 100) % 20 === 0) robot.drive({ left: 0.2, right: 0.22 });
    for (const h of timers)
      while (h.next <= now) {
        h.next += h.ms;
        h.fn();
      }
    due.advanceTo(t);
  }
  const wallMs = performance.now() - t0;
  const tm = robot.telemetry();
  process.stdout.write(
    `SerialRobot ⇄ VirtualDue (seed-floor, ${simSeconds} s): ${(simSeconds / (wallMs / 1000)).toFixed(1)}× real time, ${tm.scans} scans, link errors ${tm.linkErrors}\n`,
  );
  process.stdout.write(`wire: device → host ${(bytesToHost / simSeconds / 1000).toFixed(1)} kB/s, host → device ${(bytesToDev / simSeconds / 1000).toFixed(2)} kB/s\n`);
  await robot.close();
}

export async function run(_args: string[]): Promise<void> {
  const rng = new Rng(1);
  const ranges = Float32Array.from({ length: 360 }, () => rng.uniform(0.2, 5.5));
  const turn = encodeRevolution({ stamp: 0, angleMin: 0, angleIncrement: Math.PI / 180, rangeMin: 0.15, rangeMax: 6, ranges }, 300);
  benchDecoder(turn, rng);
  benchLinkCodec(turn);
  await benchSerialRobot();
}
