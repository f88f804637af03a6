/**
 * Decodes a whole raw LDS byte capture (what `rumbo lds decode` reads): every frame, every
 * revolution, and the summary counters.
 */
import { Xv11Decoder } from './decoder.js';
import { RevolutionAssembler, type Revolution, type RevolutionOptions } from './revolution.js';

export interface CaptureSummary {
  bytes: number;
  packets: number;
  checksumErrors: number;
  skippedBytes: number;
  /** Bytes of a frame cut off by the end of the capture. */
  pendingBytes: number;
  revolutions: number;
  droppedRevolutions: number;
  /** Median of the revolutions' speeds [rpm] (NaN without revolutions). */
  rpmMedian: number;
  readings: number;
  invalidReadings: number;
  /** The summary line of `rumbo lds decode`. */
  json: {
    packets: number;
    checksumErrors: number;
    skippedBytes: number;
    revolutions: number;
    rpmMedian: number | null;
    readings: number;
    invalidReadings: number;
  };
}

/**
 * @param bytes the capture
 * @param onRevolution gets each revolution (its scan's stamp is the frame count / 450 Hz,
 *   the nominal frame rate at 300 rpm, since a raw capture has no clock)
 */
export function decodeCapture(
  bytes: Uint8Array,
  onRevolution?: (rev: Revolution) => void,
  opts: Partial<RevolutionOptions> = {},
): CaptureSummary {
  const rpms: number[] = [];
  const asm = new RevolutionAssembler((rev) => {
    rpms.push(rev.rpm);
    onRevolution?.(rev);
  }, opts);
  let frames = 0;
  // 90 frames per revolution at 5 Hz.
  const dec = new Xv11Decoder((f) => asm.push(f, ++frames / 450));
  dec.push(bytes);
  asm.flush();
  const sorted = rpms.slice().sort((a, b) => a - b);
  const m = sorted.length;
  const rpmMedian = m === 0 ? NaN : m % 2 ? sorted[(m - 1) / 2]! : (sorted[m / 2 - 1]! + sorted[m / 2]!) / 2;
  const s = dec.stats;
  const a = asm.stats;
  return {
    bytes: bytes.length,
    packets: s.packets,
    checksumErrors: s.checksumErrors,
    skippedBytes: s.skippedBytes,
    pendingBytes: dec.pendingBytes,
    revolutions: a.revolutions,
    droppedRevolutions: a.droppedRevolutions,
    rpmMedian,
    readings: a.readings,
    invalidReadings: a.invalidReadings,
    json: {
      packets: s.packets,
      checksumErrors: s.checksumErrors,
      skippedBytes: s.skippedBytes,
      revolutions: a.revolutions,
      rpmMedian: Number.isFinite(rpmMedian) ? Math.round(rpmMedian * 100) / 100 : null,
      readings: a.readings,
      invalidReadings: a.invalidReadings,
    },
  };
}
