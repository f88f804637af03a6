import { describe, expect, it } from 'vitest';
import { getPreset } from '../../src/scene/presets.js';
import { FakeSerial, FakeSerialPort } from '../../src/serial/fake-webserial.js';
import { LinkDecoder } from '../../src/serial/link/frame.js';
import { MsgType, type LinkMessage } from '../../src/serial/link/messages.js';
import { DUE_NATIVE_USB, grantedDuePort, requestDuePort, WebSerialTransport } from '../../src/serial/webserial.js';
import type { SerialLike, SerialPortInfoLike, SerialPortLike } from '../../src/serial/webserial-types.js';

const sleep = (ms: number): Promise<void> => new Promise((r) => setTimeout(r, ms));
const scene = getPreset('seed-floor')!;

describe('WebSerial transport (against the fake navigator.serial)', () => {
  it('asks the picker for the Due native port only, and reuses a granted port without asking', async () => {
    const asked: (SerialPortInfoLike[] | undefined)[] = [];
    const fake = new FakeSerial(() => scene);
    const spy: SerialLike = Object.assign(Object.create(fake) as SerialLike, {
      requestPort: (o?: { filters?: SerialPortInfoLike[] }) => {
        asked.push(o?.filters);
        return fake.requestPort(o);
      },
      getPorts: () => fake.getPorts(),
    });
    expect(await grantedDuePort(spy)).toBeNull();
    const port = await requestDuePort(spy);
    expect(asked).toEqual([[{ usbVendorId: 0x2341, usbProductId: 0x003e }]]);
    expect(port.getInfo()).toEqual(DUE_NATIVE_USB);
    expect(await grantedDuePort(spy)).toBe(port);
    expect(asked).toHaveLength(1);
    fake.ports.forEach((p) => p.dispose());
  });

  it('never opens at 1200 baud (the erase touch)', async () => {
    const port = await FakeSerialPort.create(scene);
    await expect(WebSerialTransport.open(port, null, 1200)).rejects.toThrow(/1200 baud/);
    expect(port.openedAt).toEqual([]);
    port.dispose();
  });

  it('reads the device stream, reports an unplug, and closes cleanly', async () => {
    const port = await FakeSerialPort.create(scene);
    const t = await WebSerialTransport.open(port, null);
    expect(port.openedAt).toEqual([115200]);
    const got: LinkMessage[] = [];
    const dec = new LinkDecoder(({ msg }) => got.push(msg));
    t.onData((b) => dec.push(b));
    const closed = new Promise<string>((r) => t.onClose(r));
    // The LDS motor starts from rest at power-on: its first turn takes about half a second.
    for (let i = 0; i < 60 && !got.some((m) => m.type === MsgType.LDS); i++) await sleep(50);
    expect(got.some((m) => m.type === MsgType.LDS)).toBe(true);
    expect(dec.errors).toBe(0);
    port.unplug();
    expect(await closed).toBe('unplugged');
    port.dispose();

    const port2 = await FakeSerialPort.create(scene);
    const t2 = await WebSerialTransport.open(port2, null);
    const closed2 = new Promise<string>((r) => t2.onClose(r));
    await t2.close();
    expect(await closed2).toBe('closed');
    expect((port2 as SerialPortLike).readable).toBeNull();
    // The port can be opened again after a clean close.
    const t3 = await WebSerialTransport.open(port2, null);
    await t3.close();
    port2.dispose();
  });
});
