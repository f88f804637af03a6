/**
 * The robot button, its dialog (Connect Due (USB), Virtual robot, Disconnect) and the
 * telemetry panel. Owns the device side of the link: the WebSerial port (or the virtual
 * Due's fake port) and the SerialPump that carries its bytes to the Pilot worker through
 * the MessagePort given to host.useRobot().
 */
import type { RobotUiHost } from './host.js';
import type { RobotParams } from '../../core/params.js';
import { SerialPump } from '../../serial/message-port.js';
import { helloMismatch } from '../../serial/serial-robot.js';
import { Watchdog } from '../../serial/link/messages.js';
import { FakeSerialPort } from '../../serial/fake-webserial.js';
import { getSerial, grantedDuePort, requestDuePort, WebSerialTransport, WEBSERIAL_BROWSERS } from '../../serial/webserial.js';
import type { SerialPortLike } from '../../serial/webserial-types.js';
import { TelemetryPanel, type DeviceView } from './telemetry-panel.js';

type LinkState = 'none' | 'connecting' | 'connected' | 'lost';

/** The telemetry panel refreshes four times a second: readable, and cheap next to the link. */
const TELEMETRY_PERIOD_MS = 250;

const WD_NAME = { [Watchdog.IDLE]: 'idle', [Watchdog.OK]: 'ok', [Watchdog.TRIPPED]: 'tripped' } as const;

export class RobotUi {
  private readonly button: HTMLButtonElement;
  private readonly dialog: HTMLDialogElement;
  private readonly stateLine: HTMLElement;
  private readonly connectBtn: HTMLButtonElement;
  private readonly virtualBtn: HTMLButtonElement;
  private readonly disconnectBtn: HTMLButtonElement;
  private readonly panel: TelemetryPanel;
  private pump: SerialPump | null = null;
  private fake: FakeSerialPort | null = null;
  private label = '';
  private state: LinkState = 'none';
  private lostReason = '';
  private userClosing = false;
  private timer: ReturnType<typeof setInterval> | null = null;
  private params: RobotParams;
  private warnedMismatch = false;

  constructor(private readonly host: RobotUiHost) {
    this.params = host.scene().robot;
    const c = host.container;
    this.button = document.createElement('button');
    this.button.type = 'button';
    this.button.className = 'robot-btn';
    this.button.textContent = 'Robot';
    this.button.title = 'Drive the real robot over USB, or a virtual one';
    this.button.addEventListener('click', () => this.open());

    this.dialog = document.createElement('dialog');
    this.dialog.className = 'robot-dialog';
    this.dialog.setAttribute('aria-label', 'Robot link');
    const h = document.createElement('h2');
    h.textContent = 'Robot';
    const intro = document.createElement('p');
    intro.className = 'robot-note';
    intro.textContent = 'Drive the Arduino Due robot over its native USB port, or a virtual Due that runs the firmware itself (WebAssembly) over the simulator.';
    this.stateLine = document.createElement('p');
    this.stateLine.className = 'robot-state';
    this.stateLine.setAttribute('role', 'status');
    this.stateLine.setAttribute('aria-label', 'Robot link state');
    const actions = document.createElement('div');
    actions.className = 'robot-actions';
    this.connectBtn = this.mkButton('Connect Due (USB)', () => void this.connectDue());
    this.virtualBtn = this.mkButton('Virtual robot', () => void this.connectVirtual());
    this.disconnectBtn = this.mkButton('Disconnect', () => void this.disconnect());
    const closeBtn = this.mkButton('Close', () => this.dialog.close());
    actions.append(this.connectBtn, this.virtualBtn, this.disconnectBtn, closeBtn);
    this.dialog.append(h, intro);
    if (!getSerial()) {
      const no = document.createElement('p');
      no.className = 'robot-note';
      no.setAttribute('role', 'note');
      no.textContent = `This browser has no WebSerial, so it cannot reach the USB robot. ${WEBSERIAL_BROWSERS} The virtual robot works here.`;
      this.dialog.append(no);
    }
    this.dialog.append(this.stateLine, actions);
    c.append(this.button, this.dialog);
    this.panel = new TelemetryPanel(c);
    this.render();
    (globalThis as { __rumboRobotUi?: RobotUi }).__rumboRobotUi = this;
  }

  /** The virtual Due's port while the virtual robot is connected (tests pull its cable). */
  get virtualPort(): FakeSerialPort | null {
    return this.fake;
  }

  get linkState(): LinkState {
    return this.state;
  }

  private mkButton(text: string, onClick: () => void): HTMLButtonElement {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = text;
    b.addEventListener('click', onClick);
    return b;
  }

  open(): void {
    this.render();
    if (!this.dialog.open) this.dialog.showModal();
  }

  private render(): void {
    const busy = this.state === 'connecting' || this.state === 'connected';
    this.connectBtn.disabled = busy || !getSerial();
    this.virtualBtn.disabled = busy;
    this.disconnectBtn.disabled = this.state === 'none';
    this.disconnectBtn.textContent = this.state === 'lost' ? 'Back to simulator' : 'Disconnect';
    this.button.dataset.state = this.state;
    this.button.textContent = this.state === 'connected' ? `Robot: ${this.label}` : this.state === 'lost' ? 'Robot: disconnected' : 'Robot';
    this.stateLine.textContent =
      this.state === 'none'
        ? 'Not connected: the simulator drives.'
        : this.state === 'connecting'
          ? `Connecting to ${this.label}…`
          : this.state === 'connected'
            ? `Connected: driving ${this.label}.`
            : `${this.label} disconnected: ${this.lostReason}. The run is paused.`;
  }

  private async connectDue(): Promise<void> {
    const serial = getSerial();
    if (!serial) {
      this.host.notify(`No WebSerial in this browser. ${WEBSERIAL_BROWSERS}`, 'warn');
      return;
    }
    let port: SerialPortLike;
    try {
      port = (await grantedDuePort(serial)) ?? (await requestDuePort(serial));
    } catch (e) {
      // The user closed the picker, or no Due is plugged in.
      this.host.notify(`No Due selected: ${(e as Error).message}`, 'info');
      return;
    }
    await this.start(port, 'Due (USB)', null);
  }

  private async connectVirtual(): Promise<void> {
    let fake: FakeSerialPort;
    try {
      fake = await FakeSerialPort.create(this.host.scene());
    } catch (e) {
      this.host.notify(`Could not start the virtual robot: ${(e as Error).message}`, 'error');
      return;
    }
    await this.start(fake, 'Virtual robot', fake);
  }

  private async start(port: SerialPortLike, label: string, fake: FakeSerialPort | null): Promise<void> {
    await this.teardown();
    this.label = label;
    this.state = 'connecting';
    this.render();
    let transport: WebSerialTransport;
    try {
      transport = await WebSerialTransport.open(port, fake ? null : getSerial());
    } catch (e) {
      this.state = 'none';
      this.render();
      fake?.dispose();
      this.host.notify(`Could not open ${label}: ${(e as Error).message}`, 'error');
      return;
    }
    this.fake = fake;
    const { port1, port2 } = new MessageChannel();
    const pump = new SerialPump(transport, port1);
    this.pump = pump;
    pump.onClose((reason) => this.onLinkClosed(pump, reason));
    this.state = 'connected';
    this.userClosing = false;
    this.render();
    this.panel.show(label);
    this.timer = setInterval(() => this.tick(), TELEMETRY_PERIOD_MS);
    this.params = this.host.scene().robot;
    this.warnedMismatch = false;
    this.host.useRobot(port2, this.params, label);
    this.dialog.close();
  }

  private onLinkClosed(pump: SerialPump, reason: string): void {
    if (pump !== this.pump || this.userClosing) return;
    this.state = 'lost';
    this.lostReason = reason;
    this.render();
    this.tick();
    this.host.notify(`${this.label} disconnected (${reason}): the run is paused; its watchdog stops the wheels.`, 'error');
  }

  private tick(): void {
    if (!this.pump) return;
    const d = this.fake?.device;
    const device: DeviceView | null = d
      ? { watchdog: WD_NAME[d.watchdog], watchdogTrips: d.counters.watchdogTrips, wheels: d.wheelSpeeds }
      : null;
    const t = this.pump.telemetry();
    const mismatch = t.hello ? helloMismatch(t.hello, this.params) : null;
    if (mismatch && !this.warnedMismatch) {
      this.warnedMismatch = true;
      this.host.notify(`${this.label}: ${mismatch}. Odometry uses the scene's values.`, 'warn');
    }
    this.panel.update(t, this.state === 'connected' ? 'connected' : `lost (${this.lostReason})`, device, mismatch);
  }

  /** Disconnect (or, after a loss, go back to the simulator). */
  async disconnect(): Promise<void> {
    await this.teardown();
    this.state = 'none';
    this.render();
    this.host.useSimulator();
  }

  private async teardown(): Promise<void> {
    this.userClosing = true;
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    const pump = this.pump;
    this.pump = null;
    if (pump) await pump.close();
    this.fake?.dispose();
    this.fake = null;
    this.panel.hide();
  }
}
