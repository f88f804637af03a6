/**
 * User parameters of a SLAM engine (`rumbo slam --params`, the benchmarks' options), checked
 * against the engine's defaults and a table of allowed values before the engine is built:
 * every number has a range, every string its choices, booleans are booleans, nested blocks
 * are checked key by key, and unknown names are refused (with the nearest known one). A
 * parameter outside its range would otherwise loop (a 0 m grid cell) or allocate without
 * bound (a billion match points) deep inside the engine.
 */
import { describeRange, inRange, type Range } from '../core/limits.js';

/** What one parameter may be: a number in a range, or one of some strings. Booleans need no entry. */
export type ParamRule = Range | { oneOf: readonly string[] };
/** Rules by dotted path (`features.clustering.minPoints`). */
export type ParamRules = Readonly<Record<string, ParamRule>>;

/** A parameter that is unknown, of the wrong type or out of range: the message names it. */
export class SlamParamError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'SlamParamError';
  }
}

type Obj = Record<string, unknown>;
const isObj = (v: unknown): v is Obj => typeof v === 'object' && v !== null && !Array.isArray(v);

/** Levenshtein distance, for "did you mean". */
function distance(a: string, b: string): number {
  const d = Array.from({ length: b.length + 1 }, (_, j) => j);
  for (let i = 1; i <= a.length; i++) {
    let prev = d[0]!;
    d[0] = i;
    for (let j = 1; j <= b.length; j++) {
      const cur = d[j]!;
      d[j] = Math.min(d[j]! + 1, d[j - 1]! + 1, prev + (a[i - 1]!.toLowerCase() === b[j - 1]!.toLowerCase() ? 0 : 1));
      prev = cur;
    }
  }
  return d[b.length]!;
}

function unknown(engine: string, path: string, key: string, known: string[]): SlamParamError {
  const near = known.map((k) => ({ k, d: distance(key, k) })).sort((x, y) => x.d - y.d)[0];
  const hint = near && near.d <= Math.max(2, key.length / 3) ? ` (did you mean '${near.k}'?)` : ` (it has: ${known.slice(0, 8).join(', ')}${known.length > 8 ? ', …' : ''})`;
  return new SlamParamError(`unknown ${engine} parameter '${path}'${hint}`);
}

function checkLeaf(engine: string, path: string, def: unknown, value: unknown, rule: ParamRule | undefined): unknown {
  const shown = typeof value === 'string' ? `'${value.slice(0, 40)}'` : JSON.stringify(value)?.slice(0, 40);
  if (typeof def === 'boolean') {
    if (typeof value !== 'boolean') throw new SlamParamError(`${engine} parameter '${path}' must be true or false, got ${shown}`);
    return value;
  }
  if (!rule) throw new SlamParamError(`${engine} parameter '${path}' has no rule (an internal error)`);
  if ('oneOf' in rule) {
    if (typeof value !== 'string' || !rule.oneOf.includes(value)) throw new SlamParamError(`${engine} parameter '${path}' must be one of ${rule.oneOf.join(', ')}, got ${shown}`);
    return value;
  }
  if (typeof value !== 'number' || !inRange(value, rule)) throw new SlamParamError(`${engine} parameter '${path}' must be ${describeRange(rule)}, got ${shown}`);
  return value;
}

function merge(engine: string, prefix: string, defaults: Obj, options: unknown, rules: ParamRules): Obj {
  if (!isObj(options)) throw new SlamParamError(`${engine} parameter${prefix ? ` '${prefix.slice(0, -1)}'` : 's'} must be an object`);
  const out: Obj = { ...defaults };
  for (const [key, value] of Object.entries(options)) {
    const path = prefix + key;
    if (!Object.hasOwn(defaults, key)) throw unknown(engine, path, key, Object.keys(defaults));
    if (value === undefined) continue;
    const def = defaults[key];
    out[key] = isObj(def) ? merge(engine, `${path}.`, def, value, rules) : checkLeaf(engine, path, def, value, rules[path]);
  }
  return out;
}

/** `options` over `defaults`, every value checked; throws SlamParamError naming the first bad one. */
export function checkedParams<T extends object>(engine: string, defaults: Readonly<T>, rules: ParamRules, options: unknown = {}): T {
  return merge(engine, '', defaults as unknown as Obj, options, rules) as T;
}

/** Every leaf path of `defaults` that needs a rule (numbers and strings), for tests and docs. */
export function ruledPaths(defaults: object, prefix = ''): string[] {
  const out: string[] = [];
  for (const [k, v] of Object.entries(defaults)) {
    if (isObj(v)) out.push(...ruledPaths(v, `${prefix}${k}.`));
    else if (typeof v !== 'boolean') out.push(prefix + k);
  }
  return out;
}
