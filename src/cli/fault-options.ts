/**
 * The odometry-fault options shared by `rumbo log corrupt` and `rumbo sim`: a profile list
 * (`--faults real`, `--faults stall,stream`) and one flag per parameter, which wins over the
 * profiles. Parsed here once so both commands read and report faults the same way.
 */
import {
  combineProfiles,
  FAULT_PROFILE_NAMES,
  FAULT_PROFILES,
  validateFaults,
  type DriftFaults,
  type FaultProfileName,
  type OdometryFaultParams,
} from '../sim/odometry-faults.js';
import { CliError } from './errors.js';

/** parseArgs option specs for the fault flags. */
export const FAULT_ARG_OPTIONS = {
  faults: { type: 'string' },
  'stall-rate': { type: 'string' },
  'stall-scans': { type: 'string' },
  'slip-rate': { type: 'string' },
  'slip-scans': { type: 'string' },
  'slip-distance': { type: 'string' },
  'repeat-rate': { type: 'string' },
  'drop-rate': { type: 'string' },
  'stamp-jitter': { type: 'string' },
  'stamp-back-rate': { type: 'string' },
  'kidnap-rate': { type: 'string' },
  'kidnap-distance': { type: 'string' },
} as const;

export const FAULT_HELP = `Faults of real hardware on top of the drift (each seeded; rates are per scan):
  --faults P[,P…]       profiles: ${FAULT_PROFILE_NAMES.map((n) => n).join(', ')}
${FAULT_PROFILE_NAMES.filter((n) => n !== 'none')
  .map((n) => `                          ${n.padEnd(7)} ${FAULT_PROFILES[n].description}`)
  .join('\n')}
  --stall-rate P        odometry freezes, then catches up in one step
  --stall-scans A-B     a stall lasts A to B scans (default 1-6)
  --slip-rate P         slip bursts: phantom wheel travel or an unreported push
  --slip-scans A-B      a burst lasts A to B scans (default 1-4)
  --slip-distance M     error per scan of a burst [m] (default 0.1)
  --repeat-rate P       the scan repeats the previous revolution's ranges
  --drop-rate P         the scan is lost
  --stamp-jitter S      Gaussian stamp jitter [s, σ]
  --stamp-back-rate P   the stamp lies a few ms before the previous one
  --kidnap-rate P       picked up: scans lost and odometry blind until put down
  --kidnap-distance M   how far it is carried [m] (default 1.5)`;

type Values = Partial<Record<keyof typeof FAULT_ARG_OPTIONS, string>>;

function num(v: string, flag: string): number {
  const x = Number(v);
  if (v.trim() === '' || !Number.isFinite(x)) throw new CliError(`--${flag}: expected a number, got '${v}'`);
  return x;
}

function range(v: string, flag: string): [number, number] {
  const m = /^\s*(\d+)\s*(?:-\s*(\d+)\s*)?$/.exec(v);
  if (!m) throw new CliError(`--${flag}: expected a whole number or a range like 1-6, got '${v}'`);
  const lo = Number(m[1]);
  return [lo, m[2] === undefined ? lo : Number(m[2])];
}

/** The flag of each parameter a flag sets, so a message names what the user typed. */
const FLAG_OF: Partial<Record<keyof OdometryFaultParams, string>> = {
  stallRate: 'stall-rate',
  slipRate: 'slip-rate',
  slipDistance: 'slip-distance',
  repeatRate: 'repeat-rate',
  dropRate: 'drop-rate',
  stampJitter: 'stamp-jitter',
  stampBackRate: 'stamp-back-rate',
  kidnapRate: 'kidnap-rate',
  kidnapDistance: 'kidnap-distance',
  stallMinScans: 'stall-scans',
  slipMinScans: 'slip-scans',
};

/** validateFaults' message with parameter names as flags ("stallRate: …" → "--stall-rate: …"). */
function flagNames(message: string): string {
  return message
    .replace(/\b(stall|slip)MinScans\/\1MaxScans\b/g, (_m, k: string) => `--${k}-scans`)
    .replace(/\b[a-z]+[A-Z][A-Za-z]*\b/g, (k) => (FLAG_OF[k as keyof OdometryFaultParams] ? `--${FLAG_OF[k as keyof OdometryFaultParams]}` : k));
}

export interface ParsedFaults {
  profiles: FaultProfileName[];
  faults: OdometryFaultParams;
  drift: DriftFaults;
  /** The flags that reproduce this setting, for the log's header comment. */
  summary: string;
}

/** Profiles, then explicit flags; throws a CliError naming the flag on bad input. */
export function parseFaultOptions(values: Values): ParsedFaults {
  const profiles: FaultProfileName[] = [];
  if (values.faults !== undefined) {
    for (const raw of values.faults.split(',')) {
      const n = raw.trim();
      if (!(FAULT_PROFILE_NAMES as string[]).includes(n)) throw new CliError(`--faults: unknown profile '${n}' (have: ${FAULT_PROFILE_NAMES.join(', ')})`);
      profiles.push(n as FaultProfileName);
    }
  }
  const { faults, drift } = combineProfiles(profiles);
  const set = (flag: keyof Values, key: keyof OdometryFaultParams): void => {
    const v = values[flag];
    if (v !== undefined) faults[key] = num(v, flag);
  };
  set('stall-rate', 'stallRate');
  set('slip-rate', 'slipRate');
  set('slip-distance', 'slipDistance');
  set('repeat-rate', 'repeatRate');
  set('drop-rate', 'dropRate');
  set('stamp-jitter', 'stampJitter');
  set('stamp-back-rate', 'stampBackRate');
  set('kidnap-rate', 'kidnapRate');
  set('kidnap-distance', 'kidnapDistance');
  if (values['stall-scans'] !== undefined) [faults.stallMinScans, faults.stallMaxScans] = range(values['stall-scans'], 'stall-scans');
  if (values['slip-scans'] !== undefined) [faults.slipMinScans, faults.slipMaxScans] = range(values['slip-scans'], 'slip-scans');
  const bad = validateFaults(faults);
  if (bad) throw new CliError(`fault options: ${flagNames(bad)}`);
  const parts: string[] = [];
  if (profiles.length) parts.push(`--faults ${profiles.join(',')}`);
  for (const flag of Object.keys(FAULT_ARG_OPTIONS) as (keyof Values)[]) {
    if (flag !== 'faults' && values[flag] !== undefined) parts.push(`--${flag} ${values[flag]}`);
  }
  return { profiles, faults, drift, summary: parts.join(' ') };
}
