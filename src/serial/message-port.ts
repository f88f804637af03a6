/**
 * Carrying the link over a MessagePort, because the Pilot (and its SerialRobot) runs in a
 * Web Worker while WebSerial lives on the main thread.
 *
 *   main thread:  SerialPort ⇄ WebSerialTransport ⇄ SerialPump ⇄ port1
 *   worker:       port2 ⇄ MessagePortTransport ⇄ SerialRobot ⇄ Pilot
 *
 * Messages on the port: a Uint8Array is link bytes (both directions); a control object
 * `{ type: 'closed', reason }` (pump → worker: the device is gone) or `{ type: 'close' }`
 * (worker → pump: release the device).
 */
import { LinkMonitor, type LinkTelemetry } from './link-monitor.js';
import type { ByteTransport } from './transport.js';

export type PortControl = { type: 'closed'; reason: string } | { type: 'close' };

/** The minimal MessagePort surface (DOM MessagePort and Node's worker_threads one both fit). */
export interface MessagePortLike {
  postMessage(message: unknown, transfer?: Transferable[]): void;
  onmessage: ((ev: MessageEvent) => void) | null;
  close(): void;
  start?(): void;
}

function post(port: MessagePortLike, bytes: Uint8Array): void {
  // Copy: the caller may reuse its buffer, and a transferred buffer is gone for the sender.
  const copy = bytes.slice();
  port.postMessage(copy, [copy.buffer]);
}

/** Worker side: a ByteTransport over a MessagePort from the main thread's SerialPump. */
export class MessagePortTransport implements ByteTransport {
  private dataCb: ((b: Uint8Array) => void) | null = null;
  private closeCb: ((reason: string) => void) | null = null;
  private done = false;

  constructor(private readonly port: MessagePortLike) {
    port.onmessage = (ev: MessageEvent) => {
      const d = ev.data as unknown;
      if (d instanceof Uint8Array) this.dataCb?.(d);
      else if (d && typeof d === 'object' && (d as PortControl).type === 'closed') this.finish((d as { reason: string }).reason);
    };
    port.start?.();
  }

  write(bytes: Uint8Array): void {
    if (!this.done) post(this.port, bytes);
  }
  onData(cb: (bytes: Uint8Array) => void): void {
    this.dataCb = cb;
  }
  onClose(cb: (reason: string) => void): void {
    this.closeCb = cb;
  }
  private finish(reason: string): void {
    if (this.done) return;
    this.done = true;
    this.closeCb?.(reason);
  }
  close(): Promise<void> {
    if (!this.done) {
      const msg: PortControl = { type: 'close' };
      this.port.postMessage(msg);
      this.finish('closed');
    }
    this.port.close();
    return Promise.resolve();
  }
}

/**
 * Main-thread side: pumps bytes between the device's transport and the worker's port, and
 * watches them (LinkMonitor) for the telemetry panel.
 */
export class SerialPump {
  readonly monitor: LinkMonitor;
  private closeCbs: ((reason: string) => void)[] = [];
  private closedReason: string | null = null;

  constructor(
    readonly transport: ByteTransport,
    private readonly port: MessagePortLike,
    now: () => number = () => performance.now(),
  ) {
    this.monitor = new LinkMonitor(now);
    transport.onData((b) => {
      this.monitor.deviceBytes(b);
      post(port, b);
    });
    transport.onClose((reason) => {
      this.closedReason = reason;
      const msg: PortControl = { type: 'closed', reason };
      port.postMessage(msg);
      for (const cb of this.closeCbs) cb(reason);
    });
    port.onmessage = (ev: MessageEvent) => {
      const d = ev.data as unknown;
      if (d instanceof Uint8Array) {
        this.monitor.hostBytes(d);
        transport.write(d);
      } else if (d && typeof d === 'object' && (d as PortControl).type === 'close') void this.close();
    };
    port.start?.();
  }

  get closed(): string | null {
    return this.closedReason;
  }

  telemetry(): LinkTelemetry {
    return this.monitor.telemetry();
  }

  onClose(cb: (reason: string) => void): void {
    this.closeCbs.push(cb);
  }

  /** Releases the device (the worker's SerialRobot hears "closed"). */
  async close(): Promise<void> {
    await this.transport.close();
  }
}
