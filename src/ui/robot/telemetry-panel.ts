/**
 * The robot's telemetry panel: LDS rpm, frame error rates, round-trip latency, the
 * device's watchdog, drops. Reads a LinkTelemetry snapshot (from the main-thread pump) and,
 * for the virtual robot, what the virtual device itself reports.
 */
import type { LinkTelemetry } from '../../serial/link-monitor.js';

export interface DeviceView {
  /** The virtual device's own view (only for the virtual robot). */
  watchdog: 'idle' | 'ok' | 'tripped';
  watchdogTrips: number;
  wheels: { left: number; right: number };
}

/**
 * When a reading is flagged: the XV-11 LDS spins at 300 rpm (5 scans/s) and its revolutions
 * come out wrong beyond ±10 %; more than 1 % bad link frames or 2 % bad LDS frames (the LDS
 * checksum fails now and then by itself) means a cable or power problem; a 100 ms round trip is
 * half a scan period.
 */
export const TELEMETRY_LIMITS = Object.freeze({ ldsRpm: 300, ldsRpmTolerance: 30, linkErrorRate: 0.01, ldsErrorRate: 0.02, latencyMs: 100 });

const pct = (x: number): string => `${(100 * x).toFixed(x < 0.01 ? 2 : 1)} %`;

export class TelemetryPanel {
  readonly el: HTMLElement;
  private readonly title: HTMLElement;
  private readonly list: HTMLElement;
  private readonly cells = new Map<string, HTMLElement>();

  constructor(parent: HTMLElement) {
    this.el = document.createElement('section');
    this.el.className = 'robot-telemetry';
    this.el.setAttribute('aria-label', 'Robot telemetry');
    this.el.hidden = true;
    this.title = document.createElement('h2');
    this.list = document.createElement('dl');
    this.el.append(this.title, this.list);
    parent.appendChild(this.el);
  }

  private set(label: string, value: string, bad = false): void {
    let dd = this.cells.get(label);
    if (!dd) {
      const dt = document.createElement('dt');
      dt.textContent = label;
      dd = document.createElement('dd');
      dd.setAttribute('aria-label', label);
      this.list.append(dt, dd);
      this.cells.set(label, dd);
    }
    dd.textContent = value;
    dd.dataset.bad = String(bad);
  }

  show(label: string): void {
    this.title.textContent = label;
    this.el.hidden = false;
  }

  hide(): void {
    this.el.hidden = true;
  }

  update(t: LinkTelemetry, link: string, device: DeviceView | null, mismatch: string | null = null): void {
    this.set('Link', link, link !== 'connected');
    const L = TELEMETRY_LIMITS;
    this.set('LDS speed', Number.isFinite(t.rpm) ? `${t.rpm.toFixed(1)} rpm` : '—', Number.isFinite(t.rpm) && Math.abs(t.rpm - L.ldsRpm) > L.ldsRpmTolerance);
    this.set('Link frame errors', `${pct(t.linkErrorRate)} (${t.linkErrors})`, t.linkErrorRate > L.linkErrorRate);
    this.set('LDS frame errors', `${pct(t.ldsErrorRate)} (${t.ldsChecksumErrors})`, t.ldsErrorRate > L.ldsErrorRate);
    this.set('Latency', Number.isFinite(t.latencyMs) ? `${t.latencyMs.toFixed(1)} ms` : '—', t.latencyMs > L.latencyMs);
    this.set('Watchdog', t.watchdog, t.watchdog === 'tripped');
    this.set('Dropped by device', String(t.txDropped), t.txDropped > 0);
    this.set('Stale drives', String(t.staleDrives));
    // The device's own safety net: its loop stalled (the step interrupt stopped the wheels),
    // it restarted (its hardware watchdog), it refused a SET as out of range.
    if (t.loopStalls > 0 || t.reboots > 0) this.set('Device restarts / loop stalls', `${t.reboots} / ${t.loopStalls}`, true);
    if (t.setRefusals > 0) this.set('Refused settings', `${t.setRefusals}: ${t.lastError}`, true);
    if (mismatch) this.set('Parameters', mismatch, true);
    if (t.hello) this.set('Firmware', `${t.hello.fwMajor}.${t.hello.fwMinor}.${t.hello.fwPatch} (protocol ${t.hello.protocol})`);
    if (device) {
      this.set('Device watchdog', device.watchdog === 'tripped' ? 'tripped: wheels stopped' : device.watchdog, device.watchdog === 'tripped');
      this.set('Device wheels', `${device.wheels.left.toFixed(2)} / ${device.wheels.right.toFixed(2)} m/s`);
      this.set('Watchdog trips', String(device.watchdogTrips), device.watchdogTrips > 0);
    }
  }
}
