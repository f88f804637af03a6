/**
 * A fake navigator.serial whose one port is a VirtualDue (the firmware in WebAssembly over
 * the simulator): the whole serial path (WebSerialTransport → pump → worker → SerialRobot)
 * runs against the firmware in the browser, without hardware. Offered in the UI as "virtual
 * robot", enabled for the "Connect Due (USB)" button too with the URL flag `?fakeserial=1`
 * (or installFakeSerial() from a Playwright init script).
 *
 * The device runs in real time (a 10 ms timer paces the simulator's clock, which is the
 * device's) from the moment the port is created, like a powered robot; `unplug()` cuts the
 * USB cable: the page sees a read error and a 'disconnect' event, the device keeps running
 * and its watchdog stops the wheels.
 */
import type { Scene } from '../scene/types.js';
import { VirtualDue, type VirtualDueOptions } from './virtual-due.js';
import { DUE_NATIVE_USB, ERASE_BAUD } from './webserial.js';
import type { SerialLike, SerialOpenOptions, SerialPortInfoLike, SerialPortLike } from './webserial-types.js';

export class FakeSerialPort extends EventTarget implements SerialPortLike {
  readonly device: VirtualDue;
  private ctrl: ReadableStreamDefaultController<Uint8Array> | null = null;
  private _readable: ReadableStream<Uint8Array> | null = null;
  private _writable: WritableStream<Uint8Array> | null = null;
  private timer: ReturnType<typeof setInterval>;
  private readonly t0 = performance.now();
  /** Baud rates the page opened the port with (the e2e checks 1200 never appears). */
  readonly openedAt: number[] = [];
  plugged = true;
  /** Longest pause of the main thread between two device ticks [ms] (a stall > 200 ms starves the watchdog). */
  maxTickGapMs = 0;

  /** A virtual Due, powered on (the firmware loads asynchronously). */
  static async create(scene: Scene, opts: Partial<VirtualDueOptions> = {}): Promise<FakeSerialPort> {
    let port: FakeSerialPort | null = null;
    const device = await VirtualDue.create(scene, (b) => port?.fromDevice(b), opts);
    port = new FakeSerialPort(device);
    return port;
  }

  private constructor(device: VirtualDue) {
    super();
    this.device = device;
    // Until a page opens the port, nobody has it open.
    device.close();
    let last = performance.now();
    this.timer = setInterval(() => {
      const now = performance.now();
      this.maxTickGapMs = Math.max(this.maxTickGapMs, now - last);
      last = now;
      this.device.advanceTo((now - this.t0) / 1000);
    }, 10);
  }

  get readable(): ReadableStream<Uint8Array> | null {
    return this._readable;
  }
  get writable(): WritableStream<Uint8Array> | null {
    return this._writable;
  }

  getInfo(): SerialPortInfoLike {
    return { ...DUE_NATIVE_USB };
  }

  open(options: SerialOpenOptions): Promise<void> {
    if (!this.plugged) return Promise.reject(new DOMException('The device has been lost.', 'NetworkError'));
    if (this._readable) return Promise.reject(new DOMException('The port is already open.', 'InvalidStateError'));
    this.openedAt.push(options.baudRate);
    if (options.baudRate === ERASE_BAUD) {
      // What the real board does: the bootloader erases the flash. Make it loud.
      this.device.unplug();
      return Promise.reject(new Error('virtual Due: opened at 1200 baud, the board would be erased'));
    }
    this._readable = new ReadableStream<Uint8Array>({
      start: (c) => {
        this.ctrl = c;
      },
    });
    this._writable = new WritableStream<Uint8Array>({
      write: (chunk) => {
        if (!this.plugged) throw new DOMException('The device has been lost.', 'NetworkError');
        this.device.receive(chunk);
      },
    });
    this.device.replug();
    return Promise.resolve();
  }

  close(): Promise<void> {
    try {
      this.ctrl?.close();
    } catch {
      // errored already (unplugged)
    }
    this.ctrl = null;
    this._readable = null;
    this._writable = null;
    // Nobody has the USB port open now: the device's writes go nowhere.
    this.device.close();
    return Promise.resolve();
  }

  private fromDevice(b: Uint8Array): void {
    if (this.plugged) this.ctrl?.enqueue(b);
  }

  /** Pulls the cable. */
  unplug(): void {
    if (!this.plugged) return;
    this.plugged = false;
    this.device.unplug();
    try {
      this.ctrl?.error(new DOMException('The device has been lost.', 'NetworkError'));
    } catch {
      // closed already
    }
    this.ctrl = null;
    // Chrome fires 'disconnect' at the port (and it bubbles to navigator.serial with the
    // port as target); the transport listens on the port.
    this.dispatchEvent(new Event('disconnect'));
  }

  /** Stops the device's clock (page teardown). */
  dispose(): void {
    clearInterval(this.timer);
  }
}

/** A navigator.serial with one virtual Due, created when the user picks it. */
export class FakeSerial extends EventTarget implements SerialLike {
  readonly ports: FakeSerialPort[] = [];
  private granted = false;

  constructor(
    private readonly scene: () => Scene,
    private readonly opts: Partial<VirtualDueOptions> = {},
  ) {
    super();
  }

  /** The port the user "picked": the filters must admit the Due's native port. */
  requestPort(options?: { filters?: SerialPortInfoLike[] }): Promise<SerialPortLike> {
    const f = options?.filters;
    const ok = !f || f.length === 0 || f.some((x) => (x.usbVendorId ?? DUE_NATIVE_USB.usbVendorId) === DUE_NATIVE_USB.usbVendorId && (x.usbProductId ?? DUE_NATIVE_USB.usbProductId) === DUE_NATIVE_USB.usbProductId);
    if (!ok) return Promise.reject(new DOMException('No port selected by the user.', 'NotFoundError'));
    this.granted = true;
    return this.current();
  }

  async getPorts(): Promise<SerialPortLike[]> {
    return this.granted ? [await this.current()] : [];
  }

  /** The plugged-in virtual Due (a new one after an unplug: a fresh boot). */
  async current(): Promise<FakeSerialPort> {
    const p = this.ports.at(-1);
    if (p && p.plugged) return p;
    const fresh = await FakeSerialPort.create(this.scene(), this.opts);
    this.ports.push(fresh);
    return fresh;
  }
}

/** Replaces navigator.serial with a FakeSerial (for ?fakeserial=1 and Playwright). */
export function installFakeSerial(scene: () => Scene, opts: Partial<VirtualDueOptions> = {}): FakeSerial {
  const fake = new FakeSerial(scene, opts);
  Object.defineProperty(navigator, 'serial', { value: fake, configurable: true });
  (globalThis as { __rumboFakeSerial?: FakeSerial }).__rumboFakeSerial = fake;
  return fake;
}
