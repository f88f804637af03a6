/**
 * The field checks of the scene parser (./parse.ts): numbers, partial overrides of a default
 * block, and the rule of every robot, lidar and noise field. The ranges come from
 * src/core/limits.ts, so the file format, the app and the command line refuse the same values.
 */
import { describeRange, inRange, LIDAR_BEAMS, LIDAR_RANGE_M, LIDAR_RATE_HZ, MAX_COORDINATE_M, ROBOT_RANGES, type Range } from '../../core/limits.js';
import type { SceneError } from './errors.js';

export type Obj = Record<string, unknown>;

export function isObj(v: unknown): v is Obj {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

export class Checker {
  readonly errors: SceneError[] = [];

  err(path: string, message: string): void {
    this.errors.push({ path, message });
  }

  num(v: unknown, path: string): number | undefined {
    if (typeof v !== 'number' || !Number.isFinite(v)) {
      this.err(path, v === undefined ? 'missing' : 'expected a number');
      return undefined;
    }
    return v;
  }

  /** A position [m]: a finite number within ±MAX_COORDINATE_M. */
  coordinate(v: unknown, path: string): number | undefined {
    const n = this.num(v, path);
    if (n === undefined) return undefined;
    if (Math.abs(n) > MAX_COORDINATE_M) {
      this.err(path, `${n} m is farther from the origin than rumbo takes (±${MAX_COORDINATE_M} m)`);
      return undefined;
    }
    return n;
  }

  /** Validates a partial override of `defaults`: known keys, numbers, per-key rule. */
  params<T extends object>(
    v: unknown,
    path: string,
    defaults: Readonly<T>,
    rule: (key: string, value: number, path: string) => string | null,
    special: Record<string, (value: unknown, path: string) => unknown> = {},
  ): T {
    const out = { ...defaults } as Record<string, unknown>;
    if (v === undefined) return out as T;
    if (!isObj(v)) {
      this.err(path, 'expected an object');
      return out as T;
    }
    for (const [k, val] of Object.entries(v)) {
      const p = `${path}.${k}`;
      if (!(k in defaults)) {
        this.err(p, `unknown field (expected one of ${Object.keys(defaults).join(', ')})`);
        continue;
      }
      const sp = special[k];
      if (sp) {
        const r = sp(val, p);
        if (r !== undefined) out[k] = r;
        continue;
      }
      const n = this.num(val, p);
      if (n === undefined) continue;
      const problem = rule(k, n, p);
      if (problem) this.err(p, problem);
      else out[k] = n;
    }
    return out as T;
  }
}

const within = (v: number, r: Range, unit = ''): string | null => (inRange(v, r) ? null : `must be ${describeRange(r)}${unit}, got ${v}`);
const nonNegative = (v: number): string | null => (v >= 0 ? null : 'must not be negative');
const probability = (v: number): string | null => (v >= 0 && v <= 1 ? null : 'must be a probability in [0, 1]');
/** Noise magnitudes: relative errors and σ's beyond 1 (100 %, 1 m) simulate no sensor. */
const NOISE_SCALE: Range = { min: 0, max: 1 };
/** Slip events per metre: at 100 the wheels slip every centimetre. */
const SLIP_RATE: Range = { min: 0, max: 100 };

export function robotRule(k: string, v: number): string | null {
  const r = ROBOT_RANGES[k];
  return r ? within(v, r) : null;
}

export function lidarRule(k: string, v: number): string | null {
  if (k === 'beams') return within(v, LIDAR_BEAMS);
  if (k === 'rateHz') return within(v, LIDAR_RATE_HZ, ' Hz');
  if (k === 'rangeMin') return v >= 0 && v < LIDAR_RANGE_M.max ? null : `must be a number in 0..${LIDAR_RANGE_M.max} m, got ${v}`;
  if (k === 'rangeMax') return within(v, LIDAR_RANGE_M, ' m');
  return null; // mountYaw: any angle
}

export function lidarNoiseRule(k: string, v: number): string | null {
  if (k === 'dropout' || k === 'maxRangeProb') return probability(v);
  return nonNegative(v) ?? within(v, NOISE_SCALE);
}

export function odometryNoiseRule(k: string, v: number): string | null {
  if (k === 'radiusBias' || k === 'baseBias') return v > -0.5 && v < 0.5 ? null : 'must be a relative error in (−0.5, 0.5)';
  if (k === 'slipRate') return nonNegative(v) ?? within(v, SLIP_RATE, ' per metre');
  return nonNegative(v) ?? within(v, NOISE_SCALE);
}
