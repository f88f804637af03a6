/**
 * The robot-link UI: mountRobotUi(host) puts the "Robot" button, its dialog and the
 * telemetry panel into host.container. With `?fakeserial=1` in the URL, navigator.serial is
 * replaced by a virtual Due (src/serial/fake-webserial.ts), so "Connect Due (USB)" works
 * without hardware (Playwright uses it).
 */
import './robot.css';
import type { RobotUiHost } from './host.js';
import { installFakeSerial } from '../../serial/fake-webserial.js';
import { RobotUi } from './robot-ui.js';

export type { RobotUiHost } from './host.js';

export function mountRobotUi(host: RobotUiHost): RobotUi {
  if (new URLSearchParams(location.search).get('fakeserial') === '1') installFakeSerial(() => host.scene());
  return new RobotUi(host);
}
