import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { FirmwareBoard, type BoardConfig } from '../../src/serial/firmware/index.js';
import { encodeFrame, LinkDecoder } from '../../src/serial/link/frame.js';
import { MsgType, type HelloMsg, type LinkMessage, type StatusMsg } from '../../src/serial/link/messages.js';

interface Step {
  scenario?: string;
  t?: number;
  msg?: 'drive' | 'heartbeat' | 'heartbeats' | 'stop' | 'set' | 'stall';
  seq?: number;
  left?: number;
  right?: number;
  age?: number;
  rpm?: number;
  accel?: number;
  every?: number;
  until?: number;
  ms?: number;
  probe?: 'target' | 'watchdog' | 'speed' | 'moving';
  expect?: 'staleDrives' | 'watchdogTrips' | 'tripMs' | 'setRefusals' | 'lastRefusal' | 'loopStalls' | 'staleCommands' | 'watchdogResets' | 'statusRefusal' | 'hello';
  value?: number;
  count?: number;
  index?: number;
  tol?: number;
  resetCause?: number;
}

/** The firmware's own defaults (DeviceConfig in device.h), as the host scenario test boots it. */
const DEVICE_DEFAULTS: BoardConfig = { wheelRadiusUm: 35000, wheelBaseUm: 200000, stepsPerRev: 200, microsteps: 16, maxWheelSpeedMmS: 300, maxWheelAccelMmS2: 500, ldsTargetRpm: 300 };

const lines = JSON.parse(readFileSync(new URL('../vectors/device-scenario.json', import.meta.url), 'utf8')) as Step[];
const scenarios: { name: string; steps: Step[] }[] = [];
for (const s of lines) {
  if (s.scenario !== undefined) scenarios.push({ name: s.scenario, steps: [] });
  else if (s.t !== undefined) scenarios.at(-1)!.steps.push(s);
}

describe('the firmware in WebAssembly follows the shared device scenarios (same file as the host build)', () => {
  it('has the scenarios of both issues', () => {
    expect(scenarios.length).toBeGreaterThanOrEqual(8);
  });
  for (const sc of scenarios) {
    it(sc.name, async () => {
      const board = await FirmwareBoard.create(DEVICE_DEFAULTS);
      const trips: number[] = [];
      let lastWd = board.watchdog;
      let nowMs = 0;
      let seq = 0;
      let beat: { from: number; every: number; until: number } | null = null;
      let status: StatusMsg | null = null;
      let hello: HelloMsg | null = null;
      const fromDevice = new LinkDecoder(({ msg }) => {
        if (msg.type === MsgType.STATUS) status = msg;
        else if (msg.type === MsgType.HELLO) hello = msg;
      });
      const send = (m: LinkMessage): void => void board.hostBytes(encodeFrame(m, seq++));
      const heartbeat = (): void => send({ type: MsgType.HEARTBEAT, token: seq });
      const advance = (ms: number): void => {
        while (nowMs < ms) {
          board.run(1000);
          nowMs++;
          fromDevice.push(board.takeOutput());
          if (board.watchdog !== lastWd && board.watchdog === 2) trips.push(nowMs);
          lastWd = board.watchdog;
          if (beat && nowMs >= beat.from && nowMs <= beat.until && (nowMs - beat.from) % beat.every === 0) heartbeat();
        }
      };
      for (const s of sc.steps) {
        advance(s.t!);
        const at = `at ${s.t} ms: ${JSON.stringify(s)}`;
        const c = board.counters;
        if (s.msg === 'heartbeats') {
          beat = { from: s.t!, every: s.every!, until: s.until! };
          heartbeat();
        } else if (s.msg === 'stall') {
          board.stallLoop(s.ms! * 1000);
        } else if (s.msg) {
          const m: LinkMessage =
            s.msg === 'drive'
              ? { type: MsgType.DRIVE, driveSeq: s.seq!, leftUmS: s.left!, rightUmS: s.right!, cmdAgeMs: s.age ?? 0 }
              : s.msg === 'heartbeat'
                ? { type: MsgType.HEARTBEAT, token: seq }
                : s.msg === 'set'
                  ? { type: MsgType.SET, ldsTargetRpm: s.rpm!, maxWheelAccelMmS2: s.accel! }
                  : { type: MsgType.STOP };
          send(m);
        } else if (s.probe === 'target') {
          expect(board.targetQ, at).toEqual({ left: board.speedQOf(s.left!), right: board.speedQOf(s.right!) });
        } else if (s.probe === 'speed') {
          expect(board.speedQ, at).toEqual({ left: board.speedQOf(s.left!), right: board.speedQOf(s.right!) });
        } else if (s.probe === 'moving') {
          expect(board.speedQ.left !== 0 || board.speedQ.right !== 0 ? 1 : 0, at).toBe(s.value);
        } else if (s.probe === 'watchdog') {
          expect(board.watchdog, at).toBe(s.value);
        } else if (s.expect === 'tripMs') {
          expect(trips.length, at).toBeGreaterThan(s.index!);
          expect(Math.abs(trips[s.index!]! - s.value!), `${at}: tripped at ${trips[s.index!]} ms`).toBeLessThanOrEqual(s.tol!);
        } else if (s.expect === 'statusRefusal') {
          const st = status as StatusMsg | null;
          expect(st, at).not.toBeNull();
          expect([st!.setRefusals, st!.lastRefusal], at).toEqual([s.count, s.value]);
        } else if (s.expect === 'hello') {
          const h = hello as HelloMsg | null;
          expect(h, at).not.toBeNull();
          expect(h!.resetCause, at).toBe(s.resetCause);
          expect(h!.uptimeMs, at).toBeLessThan(10);
          expect(h!.stopDecelMmS2, at).toBe(4000);
        } else if (s.expect !== undefined && s.expect in c) {
          expect(c[s.expect as keyof typeof c], at).toBe(s.value);
        } else {
          throw new Error(`unknown scenario step ${at}`);
        }
      }
    });
  }
});
