import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { FirmwareBoard, type BoardConfig } from '../../src/serial/firmware/index.js';
import { encodeFrame } from '../../src/serial/link/frame.js';
import { MsgType, type LinkMessage } from '../../src/serial/link/messages.js';

interface Step {
  scenario?: string;
  t?: number;
  msg?: 'drive' | 'heartbeat' | 'stop';
  seq?: number;
  left?: number;
  right?: number;
  probe?: 'target' | 'watchdog';
  expect?: 'staleDrives' | 'watchdogTrips' | 'tripMs';
  value?: number;
  index?: number;
  tol?: number;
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
  it('has scenarios', () => {
    expect(scenarios.length).toBeGreaterThanOrEqual(1);
  });
  for (const sc of scenarios) {
    it(sc.name, async () => {
      const board = await FirmwareBoard.create(DEVICE_DEFAULTS);
      const trips: number[] = [];
      let lastWd = board.watchdog;
      let nowMs = 0;
      let seq = 0;
      const advance = (ms: number): void => {
        while (nowMs < ms) {
          board.run(1000);
          nowMs++;
          if (board.watchdog !== lastWd && board.watchdog === 2) trips.push(nowMs);
          lastWd = board.watchdog;
        }
      };
      for (const s of sc.steps) {
        advance(s.t!);
        const at = `at ${s.t} ms: ${JSON.stringify(s)}`;
        if (s.msg) {
          const m: LinkMessage =
            s.msg === 'drive'
              ? { type: MsgType.DRIVE, driveSeq: s.seq!, leftUmS: s.left!, rightUmS: s.right! }
              : s.msg === 'heartbeat'
                ? { type: MsgType.HEARTBEAT, token: seq }
                : { type: MsgType.STOP };
          board.hostBytes(encodeFrame(m, seq++));
        } else if (s.probe === 'target') {
          expect(board.targetQ, at).toEqual({ left: board.speedQOf(s.left!), right: board.speedQOf(s.right!) });
        } else if (s.probe === 'watchdog') {
          expect(board.watchdog, at).toBe(s.value);
        } else if (s.expect === 'staleDrives') {
          expect(board.counters.staleDrives, at).toBe(s.value);
        } else if (s.expect === 'watchdogTrips') {
          expect(board.counters.watchdogTrips, at).toBe(s.value);
        } else if (s.expect === 'tripMs') {
          expect(trips.length, at).toBeGreaterThan(s.index!);
          expect(Math.abs(trips[s.index!]! - s.value!), `${at}: tripped at ${trips[s.index!]} ms`).toBeLessThanOrEqual(s.tol!);
        } else {
          throw new Error(`unknown scenario step ${at}`);
        }
      }
    });
  }
});
