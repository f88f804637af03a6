import type { Robot } from '../../core/contracts.js';
import type { RobotParams } from '../../core/params.js';

/**
 * The real robot in the worker: a SerialRobot (src/serial/, the robot link issue) reading and
 * writing the link's bytes over the MessagePort the robot UI handed to the page.
 */
export async function makeSerialRobot(_port: MessagePort, _params: RobotParams, label: string): Promise<Robot> {
  throw new Error(`the serial robot driver is not in this build yet (${label})`);
}
