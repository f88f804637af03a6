import type { RobotParams } from '../../core/params.js';
import type { Scene } from '../../scene/types.js';

/**
 * What the app shell offers the robot-link UI (src/ui/robot/). The shell
 * owns the Pilot worker; the robot UI owns ports, devices and the telemetry panel.
 * Bytes to and from the robot travel over a MessagePort into the Pilot worker, where a
 * SerialRobot (src/serial/) reads and writes them, so the same Pilot drives sim and robot.
 */
export interface RobotUiHost {
  /** Where the robot button, its dialog and the telemetry panel are mounted. */
  readonly container: HTMLElement;
  /** The scene being edited (the virtual robot simulates it). */
  scene(): Scene;
  /**
   * Drive this robot from now on: `port` carries the link's raw bytes (Uint8Array messages
   * both ways). The shell hands it to the Pilot worker, which builds a SerialRobot on it.
   */
  useRobot(port: MessagePort, params: RobotParams, label: string): void;
  /** Back to the simulator (after a disconnect or when the user closes the link). */
  useSimulator(): void;
  /** A message for the user (toast/banner). */
  notify(message: string, level: 'info' | 'warn' | 'error'): void;
}
