/**
 * Option parsing for every `rumbo` command, in one place: node:util's parseArgs (strict, so a
 * typo is a usage error, exit 2) plus the value checks the commands share. Limits on what a
 * user may ask for (sizes, counts) belong here, at the edge, not deep in the modules.
 *
 * Every command gets `--help`/`-h`; commands that print progress declare `quiet` (`-q`).
 */
import { parseArgs } from 'node:util';
import type { Point2, Pose2 } from '../core/pose.js';
import { CliError } from './errors.js';

type OptionSpec = { type: 'string' | 'boolean'; short?: string; multiple?: boolean; default?: string | boolean };

export const QUIET_OPTION = { quiet: { type: 'boolean', short: 'q' } } as const;

/**
 * `--start -1,2,0`: parseArgs takes a value that starts with '-' for an option, so a
 * negative number needs `--start=-1,2,0`. Joined here for string options when the value
 * is a number, which is what a user means.
 */
function joinNegativeValues(args: string[], options: Record<string, OptionSpec>): string[] {
  const out: string[] = [];
  for (let i = 0; i < args.length; i++) {
    const a = args[i]!;
    const name = a.startsWith('--') ? a.slice(2) : null;
    const next = args[i + 1];
    if (name && options[name]?.type === 'string' && next !== undefined && /^-(\d|\.\d)/.test(next)) {
      out.push(`${a}=${next}`);
      i++;
    } else out.push(a);
  }
  return out;
}

/** parseArgs with `--help` added; unknown options and missing values throw (main maps them to exit 2). */
export function parseOptions<T extends Record<string, OptionSpec>>(args: string[], options: T, allowPositionals = false) {
  return parseArgs({
    args: joinNegativeValues(args, options),
    options: { ...options, help: { type: 'boolean', short: 'h' } },
    strict: true,
    allowPositionals,
  });
}

export interface NumberRule {
  min?: number;
  max?: number;
  /** Strictly greater than min. */
  above?: number;
  integer?: boolean;
}

function describe(rule: NumberRule): string {
  const what = rule.integer ? 'an integer' : 'a number';
  if (rule.above !== undefined && rule.above === 0 && rule.max === undefined) return rule.integer ? 'a positive integer' : 'a positive number';
  if (rule.min !== undefined && rule.max !== undefined) return `${what} in ${rule.min}..${rule.max}`;
  if (rule.above !== undefined && rule.max !== undefined) return `${what} > ${rule.above} and at most ${rule.max}`;
  if (rule.min !== undefined) return `${what} ≥ ${rule.min}`;
  if (rule.above !== undefined) return `${what} > ${rule.above}`;
  return what;
}

/** `--name` as a number, or `fallback` when absent; the error names the option and the value. */
export function numberOption(value: string | undefined, name: string, fallback: number, rule: NumberRule = {}): number {
  if (value === undefined) return fallback;
  const x = value.trim() === '' ? NaN : Number(value);
  const ok =
    Number.isFinite(x) &&
    (!rule.integer || Number.isInteger(x)) &&
    (rule.min === undefined || x >= rule.min) &&
    (rule.max === undefined || x <= rule.max) &&
    (rule.above === undefined || x > rule.above);
  if (!ok) throw new CliError(`--${name}: expected ${describe(rule)}, got '${value}'`);
  return x;
}

/** Comma-separated numbers, exactly `count` of them. */
function numberList(value: string, name: string, count: number, shape: string): number[] {
  const parts = value.split(',');
  const xs = parts.map((p) => (p.trim() === '' ? NaN : Number(p)));
  if (parts.length !== count || !xs.every(Number.isFinite)) throw new CliError(`--${name}: expected ${shape}, got '${value}'`);
  return xs;
}

/** `x,y,theta` [m, m, rad]. */
export function poseOption(value: string | undefined, name: string): Pose2 | undefined {
  if (value === undefined) return undefined;
  const [x, y, theta] = numberList(value, name, 3, 'x,y,theta (m, m, rad)') as [number, number, number];
  return { x, y, theta };
}

/** `x,y` [m]. */
export function pointOption(value: string | undefined, name: string): Point2 | undefined {
  if (value === undefined) return undefined;
  const [x, y] = numberList(value, name, 2, 'x,y (m)') as [number, number];
  return { x, y };
}

/** The options `--motion-distortion` / `--no-motion-distortion` of `rumbo sim`. */
export const MOTION_DISTORTION_OPTIONS = {
  'motion-distortion': { type: 'boolean' },
  'no-motion-distortion': { type: 'boolean' },
} as const;

/** true / false when forced by `--motion-distortion` / `--no-motion-distortion`, else undefined (the scene's noise model decides). */
export function motionDistortionOption(values: { 'motion-distortion'?: boolean; 'no-motion-distortion'?: boolean }): boolean | undefined {
  const on = values['motion-distortion'] ?? false;
  const off = values['no-motion-distortion'] ?? false;
  if (on && off) throw new CliError('--motion-distortion and --no-motion-distortion: give one of them');
  return on ? true : off ? false : undefined;
}

/** One of `choices`. */
export function choiceOption<C extends string>(value: string | undefined, name: string, choices: readonly C[], fallback: C): C {
  if (value === undefined) return fallback;
  if (!(choices as readonly string[]).includes(value)) throw new CliError(`--${name}: expected one of ${choices.join(', ')}, got '${value}'`);
  return value as C;
}

/** A comma-separated subset of `choices`. */
export function choiceListOption<C extends string>(value: string | undefined, name: string, choices: readonly C[]): C[] {
  if (value === undefined) return [];
  const out: C[] = [];
  for (const raw of value.split(',')) {
    const v = raw.trim();
    if (!(choices as readonly string[]).includes(v)) throw new CliError(`--${name}: '${v}' is not one of ${choices.join(', ')}`);
    out.push(v as C);
  }
  return out;
}
