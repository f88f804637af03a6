/**
 * src/serial: the real robot's link (docs/link-protocol.md, docs/hardware.md).
 *
 * For the Pilot worker (H5's shell): the robot UI (src/ui/robot) calls
 * `host.useRobot(port, params, label)` with a MessagePort whose other end is pumped to the
 * device on the main thread. In the worker build the robot with
 *
 *     import { MessagePortTransport, SerialRobot } from '../serial/index.js';
 *     const robot = new SerialRobot(new MessagePortTransport(port), params);
 *
 * and drive it like any Robot: `next()` resolves `{ kind: 'disconnected', reason }` when
 * the device is unplugged, closed or silent (pause the Pilot, tell the user, go back to
 * the simulator with host.useSimulator() on the main thread side); `close()` stops the
 * wheels and releases the port. `robot.telemetry()` gives rpm, error rates, latency and
 * the device's watchdog state (the main thread has the same from its SerialPump).
 *
 * Port messages: Uint8Array = link bytes; `{ type: 'closed', reason }` pump → worker;
 * `{ type: 'close' }` worker → pump.
 */
export { SerialRobot, DEFAULT_SERIAL_ROBOT, type SerialRobotOptions, type SerialRobotTelemetry, type Scheduler } from './serial-robot.js';
export { MessagePortTransport, SerialPump, type PortControl, type MessagePortLike } from './message-port.js';
export { memoryTransportPair, type ByteTransport } from './transport.js';
export { LinkMonitor, type LinkTelemetry } from './link-monitor.js';
export { VirtualDue, DEFAULT_VIRTUAL_DUE, type VirtualDueOptions } from './virtual-due.js';
export { FirmwareBoard, firmwareModule, Usb, type BoardConfig, type BoardCounters, type UsbState } from './firmware/index.js';
export * as link from './link/index.js';
export * as xv11 from './xv11/index.js';
