/**
 * WebSerial transport to the Arduino Due's native USB port (SerialUSB, 2341:003E).
 *
 * - The port picker is filtered to the Due's native port, so the user cannot pick the
 *   programming port (2341:003D) by mistake.
 * - A port the user granted before is reopened without a prompt (getPorts()).
 * - Opened at 115200, NEVER at 1200: opening and closing the Due's port at 1200 baud is the
 *   bootloader's erase "touch"; open() refuses it.
 * - 'disconnect' events and read errors end the transport with reason "unplugged".
 */
import type { ByteTransport } from './transport.js';
import type { SerialLike, SerialPortLike } from './webserial-types.js';

export const DUE_NATIVE_USB = Object.freeze({ usbVendorId: 0x2341, usbProductId: 0x003e });
/** Any baud works on USB CDC except the erase touch; 115200 is also the LDS's rate. */
export const LINK_BAUD = 115200;
/** The baud rate that erases the Due. */
export const ERASE_BAUD = 1200;

/** navigator.serial when the browser has WebSerial, else null. */
export function getSerial(): SerialLike | null {
  const nav = (globalThis as { navigator?: { serial?: SerialLike } }).navigator;
  return nav?.serial ?? null;
}

export const WEBSERIAL_BROWSERS = 'WebSerial works in Chrome, Edge and Opera on desktop (not Firefox, Safari or mobile browsers).';

function isDue(port: SerialPortLike): boolean {
  const i = port.getInfo();
  return i.usbVendorId === DUE_NATIVE_USB.usbVendorId && i.usbProductId === DUE_NATIVE_USB.usbProductId;
}

/** A Due port granted earlier (no prompt), or null. */
export async function grantedDuePort(serial: SerialLike): Promise<SerialPortLike | null> {
  const ports = await serial.getPorts();
  return ports.find(isDue) ?? null;
}

/** Asks the user to pick the Due (must be called from a user gesture). */
export function requestDuePort(serial: SerialLike): Promise<SerialPortLike> {
  return serial.requestPort({ filters: [{ ...DUE_NATIVE_USB }] });
}

export class WebSerialTransport implements ByteTransport {
  private dataCb: ((b: Uint8Array) => void) | null = null;
  private closeCb: ((reason: string) => void) | null = null;
  private reader: ReadableStreamDefaultReader<Uint8Array> | null = null;
  private writer: WritableStreamDefaultWriter<Uint8Array> | null = null;
  private done = false;
  private closing = false;
  private readonly onDisconnect = (): void => this.finish('unplugged');
  /** navigator.serial's 'disconnect' names the port that went away as its target. */
  private readonly onSerialDisconnect = (e: Event): void => {
    if (e.target === this.port) this.finish('unplugged');
  };
  private readLoop: Promise<void> = Promise.resolve();

  private constructor(
    readonly port: SerialPortLike,
    private readonly serial: SerialLike | null,
  ) {}

  /** Opens `port` at `baudRate` (never 1200) and starts reading. */
  static async open(port: SerialPortLike, serial: SerialLike | null = getSerial(), baudRate = LINK_BAUD): Promise<WebSerialTransport> {
    if (baudRate === ERASE_BAUD) throw new Error('refusing to open the Due at 1200 baud: that erases its flash');
    await port.open({ baudRate, bufferSize: 1 << 16 });
    const t = new WebSerialTransport(port, serial);
    port.addEventListener('disconnect', t.onDisconnect);
    serial?.addEventListener('disconnect', t.onSerialDisconnect);
    if (!port.writable || !port.readable) throw new Error('the serial port opened without streams');
    t.writer = port.writable.getWriter();
    t.readLoop = t.read();
    return t;
  }

  write(bytes: Uint8Array): void {
    if (this.done || !this.writer) return;
    this.writer.write(bytes).catch(() => this.finish('unplugged'));
  }

  onData(cb: (bytes: Uint8Array) => void): void {
    this.dataCb = cb;
  }

  onClose(cb: (reason: string) => void): void {
    this.closeCb = cb;
  }

  private async read(): Promise<void> {
    const readable = this.port.readable;
    if (!readable) return;
    this.reader = readable.getReader();
    let reason = 'the port closed';
    try {
      for (;;) {
        const { value, done } = await this.reader.read();
        if (done) break;
        if (value && value.length > 0) this.dataCb?.(value);
      }
    } catch (e) {
      reason = this.closing ? 'closed' : 'unplugged';
      void e;
    } finally {
      try {
        this.reader.releaseLock();
      } catch {
        // already released
      }
    }
    this.finish(this.closing ? 'closed' : reason);
  }

  private finish(reason: string): void {
    if (this.done) return;
    this.done = true;
    this.port.removeEventListener('disconnect', this.onDisconnect);
    this.serial?.removeEventListener('disconnect', this.onSerialDisconnect);
    this.closeCb?.(reason);
  }

  /** Cancels the read, releases the streams and closes the port (at its current baud). */
  async close(): Promise<void> {
    this.closing = true;
    try {
      await this.reader?.cancel();
    } catch {
      // unplugged already
    }
    await this.readLoop.catch(() => {});
    try {
      await this.writer?.close();
    } catch {
      // unplugged already
    }
    try {
      this.writer?.releaseLock();
    } catch {
      // released
    }
    try {
      await this.port.close();
    } catch {
      // unplugged already
    }
    this.finish('closed');
  }
}
