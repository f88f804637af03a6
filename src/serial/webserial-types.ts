/**
 * The slice of the WebSerial API rumbo uses (TypeScript's DOM library has no WebSerial
 * types). Chrome, Edge and Opera on desktop implement it; the fake in fake-webserial.ts
 * implements the same slice.
 */
export interface SerialPortInfoLike {
  usbVendorId?: number;
  usbProductId?: number;
}

export interface SerialOpenOptions {
  baudRate: number;
  bufferSize?: number;
}

export interface SerialPortLike extends EventTarget {
  open(options: SerialOpenOptions): Promise<void>;
  close(): Promise<void>;
  readonly readable: ReadableStream<Uint8Array> | null;
  readonly writable: WritableStream<Uint8Array> | null;
  getInfo(): SerialPortInfoLike;
}

export interface SerialLike extends EventTarget {
  requestPort(options?: { filters?: SerialPortInfoLike[] }): Promise<SerialPortLike>;
  getPorts(): Promise<SerialPortLike[]>;
}
