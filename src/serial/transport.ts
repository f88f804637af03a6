/**
 * A byte pipe to the robot: WebSerial (webserial.ts), a MessagePort into the Pilot worker
 * (message-port.ts), or an in-memory pair for tests (memoryTransportPair).
 */
export interface ByteTransport {
  /** Sends bytes (the transport may copy them; never blocks). */
  write(bytes: Uint8Array): void;
  /** Registers the receiver of incoming bytes (one receiver). */
  onData(cb: (bytes: Uint8Array) => void): void;
  /** Called once when the pipe closes for good, with why ("unplugged", "closed", …). */
  onClose(cb: (reason: string) => void): void;
  /** Closes the pipe; resolves when it is released. */
  close(): Promise<void>;
}

/** A transport end whose bytes go to `deliver`; close() on either end closes both. */
class MemoryEnd implements ByteTransport {
  private dataCb: ((b: Uint8Array) => void) | null = null;
  private closeCb: ((reason: string) => void) | null = null;
  peer: MemoryEnd | null = null;
  closed = false;

  write(bytes: Uint8Array): void {
    if (this.closed) return;
    this.peer?.dataCb?.(bytes.slice());
  }
  onData(cb: (bytes: Uint8Array) => void): void {
    this.dataCb = cb;
  }
  onClose(cb: (reason: string) => void): void {
    this.closeCb = cb;
  }
  /** Ends the pipe from this side; both ends hear `reason`. */
  end(reason: string): void {
    for (const e of [this, this.peer]) {
      if (!e || e.closed) continue;
      e.closed = true;
      e.closeCb?.(reason);
    }
  }
  close(): Promise<void> {
    this.end('closed');
    return Promise.resolve();
  }
}

/** Two connected in-memory ends (synchronous delivery), for tests and the CLI. */
export function memoryTransportPair(): [ByteTransport & { end(reason: string): void }, ByteTransport & { end(reason: string): void }] {
  const a = new MemoryEnd();
  const b = new MemoryEnd();
  a.peer = b;
  b.peer = a;
  return [a, b];
}
