/**
 * Watches both directions of a link and derives what the telemetry panel shows: LDS rpm,
 * frame error rates, round-trip latency (HEARTBEAT → ECHO), the device's watchdog state and
 * counters. Used by SerialRobot (worker) and by the main-thread pump, which sees the same
 * bytes, so the panel needs nothing from the worker.
 */
import { LinkDecoder } from './link/frame.js';
import { MsgType, Refusal, ResetCause, SET_LIMITS, type HelloMsg, type StatusMsg, type WatchdogState } from './link/messages.js';

export interface LinkTelemetry {
  /** Bytes seen from the device. */
  bytesIn: number;
  /** Link frames decoded from the device. */
  frames: number;
  /** Link frames from the device that failed (COBS, CRC, header, oversize). */
  linkErrors: number;
  /** linkErrors / (frames + linkErrors), 0..1. */
  linkErrorRate: number;
  /** XV-11 frames relayed, and those the device's frame sync rejected (from STATUS). */
  ldsFrames: number;
  ldsChecksumErrors: number;
  /** ldsChecksumErrors / (ldsFrames + ldsChecksumErrors), 0..1 (device-side counters). */
  ldsErrorRate: number;
  /** LDS speed [rpm] from the last STATUS (NaN before one). */
  rpm: number;
  /** LDS motor PWM duty 0..255. */
  pwm: number;
  /** Round-trip HEARTBEAT → ECHO [ms] (smoothed), NaN before the first. */
  latencyMs: number;
  watchdog: 'idle' | 'ok' | 'tripped' | 'unknown';
  watchdogTrips: number;
  txDropped: number;
  staleDrives: number;
  /** Messages lost in transit (gaps in the device's sequence numbers) since its last boot. */
  lost: number;
  /** New boots of the device seen while connected (a HELLO whose uptime went back). */
  reboots: number;
  /** SETs the device refused as out of range. */
  setRefusals: number;
  /** Times the device's step interrupt found its loop stalled and stopped the wheels. */
  loopStalls: number;
  hello: HelloMsg | null;
  /** The last problem seen, for the user. */
  lastError: string;
}

const WD_NAMES: Record<WatchdogState, LinkTelemetry['watchdog']> = { 0: 'idle', 1: 'ok', 2: 'tripped' };

export class LinkMonitor {
  private readonly fromDev: LinkDecoder;
  private readonly fromHost: LinkDecoder;
  private readonly pending = new Map<number, number>();
  private status: StatusMsg | null = null;
  private hello: HelloMsg | null = null;
  private latency = NaN;
  private ldsFrames = 0;
  /** The device's last complaint (a refused SET, a restart), for lastError. */
  private deviceNote = '';

  constructor(private readonly now: () => number = () => performance.now()) {
    this.fromDev = new LinkDecoder((f) => {
      const msg = f.msg;
      if (msg.type === MsgType.STATUS) {
        if (msg.setRefusals !== (this.status?.setRefusals ?? 0)) this.deviceNote = refusalText(msg.lastRefusal);
        this.status = msg;
      } else if (msg.type === MsgType.HELLO) {
        this.hello = msg;
        if (f.newBoot) this.deviceNote = msg.resetCause === ResetCause.WATCHDOG ? 'the device restarted: its hardware watchdog reset it (its loop stalled)' : 'the device restarted';
      }
      else if (msg.type === MsgType.LDS) {
        this.ldsFrames += msg.frames.length / 22;
      } else if (msg.type === MsgType.ECHO) {
        const sent = this.pending.get(msg.token);
        if (sent !== undefined) {
          const rtt = this.now() - sent;
          this.latency = Number.isNaN(this.latency) ? rtt : 0.8 * this.latency + 0.2 * rtt;
          this.pending.delete(msg.token);
        }
      }
    });
    this.fromHost = new LinkDecoder(({ msg }) => {
      if (msg.type === MsgType.HEARTBEAT) {
        this.pending.set(msg.token, this.now());
        // Bounded: forget heartbeats that were never echoed.
        if (this.pending.size > 64) this.pending.delete(this.pending.keys().next().value!);
      }
    });
  }

  deviceBytes(b: Uint8Array): void {
    this.fromDev.push(b);
  }

  hostBytes(b: Uint8Array): void {
    this.fromHost.push(b);
  }

  telemetry(): LinkTelemetry {
    const s = this.fromDev.stats;
    const errs = this.fromDev.errors;
    const st = this.status;
    const ldsErr = st ? st.ldsChecksumErrors : 0;
    return {
      bytesIn: s.bytesIn,
      frames: s.frames,
      linkErrors: errs,
      linkErrorRate: s.frames + errs > 0 ? errs / (s.frames + errs) : 0,
      ldsFrames: this.ldsFrames,
      ldsChecksumErrors: ldsErr,
      ldsErrorRate: this.ldsFrames + ldsErr > 0 ? ldsErr / (this.ldsFrames + ldsErr) : 0,
      rpm: st ? st.ldsRpm64 / 64 : NaN,
      pwm: st ? st.ldsPwm : 0,
      latencyMs: this.latency,
      watchdog: st ? WD_NAMES[st.watchdog] : 'unknown',
      watchdogTrips: st ? st.watchdogTrips : 0,
      txDropped: st ? st.txDropped : 0,
      staleDrives: st ? st.staleDrives : 0,
      lost: s.lost,
      reboots: s.reboots,
      setRefusals: st ? st.setRefusals : 0,
      loopStalls: st ? st.loopStalls : 0,
      hello: this.hello,
      lastError: this.deviceNote || this.fromDev.lastError,
    };
  }
}

function refusalText(r: number): string {
  if (r === Refusal.LDS_RPM) return `the device refused a SET: LDS speed must be 0 or ${SET_LIMITS.ldsRpm[0]}–${SET_LIMITS.ldsRpm[1]} rpm`;
  if (r === Refusal.ACCEL) return `the device refused a SET: acceleration must be ${SET_LIMITS.accelMmS2[0]}–${SET_LIMITS.accelMmS2[1]} mm/s²`;
  return 'the device refused a SET';
}
