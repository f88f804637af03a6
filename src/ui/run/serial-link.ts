import type { Robot } from '../../core/contracts.js';
import type { RobotParams } from '../../core/params.js';
import { MessagePortTransport, SerialRobot } from '../../serial/index.js';

/**
 * The real robot in the worker: a SerialRobot (src/serial/) reading and writing the link's
 * bytes over the MessagePort the robot UI handed to the page (its other end is pumped to the
 * device on the main thread). The Pilot drives it exactly like the simulator.
 */
export async function makeSerialRobot(port: MessagePort, params: RobotParams, _label: string): Promise<Robot> {
  const robot = new SerialRobot(new MessagePortTransport(port), params);
  return robot;
}
