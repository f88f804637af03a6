import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { getPreset } from '../../src/scene/presets.js';
import { encodeFrame } from '../../src/serial/link/frame.js';
import { MsgType, type LinkMessage } from '../../src/serial/link/messages.js';
import { VirtualDue } from '../../src/serial/virtual-due.js';

interface Step {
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

const steps = (JSON.parse(readFileSync(new URL('../vectors/device-scenario.json', import.meta.url), 'utf8')) as Step[]).filter((s) => s.t !== undefined);

describe('VirtualDue follows the shared device scenario (same file as the firmware host tests)', () => {
  it('drops stale DRIVEs, trips its watchdog on time, starts a new session after a trip', () => {
    const due = new VirtualDue(getPreset('seed-floor')!, () => {});
    const trips: number[] = [];
    let lastWd = due.watchdog;
    let seq = 0;
    const advance = (ms: number): void => {
      // 10 ms control ticks: watch the state at each.
      while (due.deviceTime * 1000 < ms - 1e-6) {
        due.advanceTo(due.deviceTime + 0.01);
        if (due.watchdog !== lastWd && due.watchdog === 2) trips.push(due.deviceTime * 1000);
        lastWd = due.watchdog;
      }
    };
    for (const s of steps) {
      advance(s.t!);
      if (s.msg) {
        const m: LinkMessage =
          s.msg === 'drive'
            ? { type: MsgType.DRIVE, driveSeq: s.seq!, leftUmS: s.left!, rightUmS: s.right! }
            : s.msg === 'heartbeat'
              ? { type: MsgType.HEARTBEAT, token: seq }
              : { type: MsgType.STOP };
        due.receive(encodeFrame(m, seq++));
      } else if (s.probe === 'target') {
        expect(due.target, `target at ${s.t} ms`).toEqual({ left: s.left! / 1e6, right: s.right! / 1e6 });
      } else if (s.probe === 'watchdog') {
        expect(due.watchdog, `watchdog at ${s.t} ms`).toBe(s.value);
      } else if (s.expect === 'staleDrives') {
        expect(due.counters.staleDrives).toBe(s.value);
      } else if (s.expect === 'watchdogTrips') {
        expect(due.counters.watchdogTrips).toBe(s.value);
      } else if (s.expect === 'tripMs') {
        expect(Math.abs(trips[s.index!]! - s.value!), `trip ${s.index} at ${trips[s.index!]} ms`).toBeLessThanOrEqual(s.tol!);
      }
    }
  });
});
