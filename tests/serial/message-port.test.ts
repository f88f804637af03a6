import { describe, expect, it } from 'vitest';
import { getPreset } from '../../src/scene/presets.js';
import { MessagePortTransport, SerialPump, type MessagePortLike } from '../../src/serial/message-port.js';
import { SerialRobot } from '../../src/serial/serial-robot.js';
import { memoryTransportPair } from '../../src/serial/transport.js';
import { VirtualDue } from '../../src/serial/virtual-due.js';
import { PROTOCOL_VERSION } from '../../src/serial/link/messages.js';

const sleep = (ms: number): Promise<void> => new Promise((r) => setTimeout(r, ms));

/** Device ⇄ pump ⇄ MessageChannel ⇄ worker-side transport ⇄ SerialRobot, in real time. */
async function chain() {
  const scene = getPreset('seed-floor')!;
  const [hostEnd, devEnd] = memoryTransportPair();
  const due = await VirtualDue.create(scene, (b) => devEnd.write(b), { seed: 2 });
  devEnd.onData((b) => due.receive(b));
  const t0 = performance.now();
  const clock = setInterval(() => due.advanceTo((performance.now() - t0) / 1000), 10);
  const { port1, port2 } = new MessageChannel();
  const pump = new SerialPump(hostEnd, port1 as unknown as MessagePortLike);
  const robot = new SerialRobot(new MessagePortTransport(port2 as unknown as MessagePortLike), scene.robot);
  return { due, pump, robot, hostEnd, stop: () => clearInterval(clock) };
}

describe('MessagePort pump and transport (the worker path)', () => {
  it('carries scans to the worker side and commands back; the pump sees the telemetry', async () => {
    const { due, pump, robot, stop } = await chain();
    let pilot: ReturnType<typeof setInterval> | undefined;
    try {
      const s = await robot.next();
      expect(s.kind).toBe('scan');
      // A live Pilot commands at every scan; this one at 10 Hz.
      robot.drive({ left: 0.1, right: 0.1 });
      pilot = setInterval(() => robot.drive({ left: 0.1, right: 0.1 }), 100);
      // Real time on a shared machine: poll rather than trust one sleep.
      for (let i = 0; i < 60 && Math.abs(due.wheelSpeeds.left - 0.1) > 1e-5; i++) await sleep(50);
      // The LDS motor spun up from rest at power-on; the firmware's PI loop settles it within ~3 s.
      for (let i = 0; i < 120 && Math.abs(pump.telemetry().rpm - 300) > 5; i++) await sleep(50);
      expect(due.wheelSpeeds.left).toBeCloseTo(0.1, 5);
      const t = pump.telemetry();
      expect(t.rpm).toBeGreaterThan(295);
      expect(t.rpm).toBeLessThan(305);
      expect(t.latencyMs).toBeLessThan(100);
      expect(t.linkErrorRate).toBe(0);
      expect(t.watchdog).toBe('ok');
      expect(t.hello?.protocol).toBe(PROTOCOL_VERSION);
    } finally {
      clearInterval(pilot);
      await robot.close();
      stop();
    }
  });

  it('an unplug on the main thread reaches the worker as a disconnect', async () => {
    const { due, robot, hostEnd, stop } = await chain();
    try {
      await robot.next();
      robot.drive({ left: 0.2, right: 0.2 });
      await sleep(300);
      hostEnd.end('unplugged');
      due.unplug();
      // Bytes already in the channel may still deliver a scan; the disconnect follows them.
      let r = await robot.next();
      for (let i = 0; i < 2 && r.kind === 'scan'; i++) r = await robot.next();
      expect(r).toEqual({ kind: 'disconnected', reason: 'unplugged' });
      await sleep(400);
      expect(due.wheelSpeeds).toEqual({ left: 0, right: 0 });
      expect(due.counters.watchdogTrips).toBe(1);
    } finally {
      stop();
    }
  });

  it('closing the robot in the worker releases the device on the main thread', async () => {
    const { pump, robot, stop } = await chain();
    try {
      await robot.next();
      const closed = new Promise<string>((r) => pump.onClose(r));
      await robot.close();
      expect(await closed).toBe('closed');
    } finally {
      stop();
    }
  });
});
