/**
 * A wall typed as coordinates (the Type a wall form): four numbers in metres, checked, with a
 * message naming the field at fault. No DOM: the form (panels/wall-form.ts) shows what this says.
 */
import { MIN_WALL_M, type Wall } from './scene-doc.js';

export const WALL_FIELDS = ['x1', 'y1', 'x2', 'y2'] as const;
export type WallField = (typeof WALL_FIELDS)[number];

/** Coordinates beyond this [m] are a typing slip, not a floor plan (the simulator indexes the walls' extent). */
export const MAX_TYPED_COORD_M = 1000;

export type TypedWall = { ok: true; wall: Wall } | { ok: false; field: WallField; message: string };

/** A number of metres as typed: a dot or a comma for decimals, spaces around it ignored. */
function metres(text: string): number | null {
  const t = text.trim().replace(/^([+-]?\d*),(\d+)$/, '$1.$2');
  if (!/^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(t)) return null;
  return Number(t);
}

export function parseTypedWall(fields: Readonly<Record<WallField, string>>): TypedWall {
  const v: number[] = [];
  for (const f of WALL_FIELDS) {
    const text = fields[f];
    if (text.trim() === '') return { ok: false, field: f, message: `${f} is empty: type a number of metres` };
    const x = metres(text);
    if (x === null) return { ok: false, field: f, message: `${f}: '${text.trim().slice(0, 20)}' is not a number of metres` };
    if (Math.abs(x) > MAX_TYPED_COORD_M) return { ok: false, field: f, message: `${f}: ${x} m is too far out (within ±${MAX_TYPED_COORD_M} m)` };
    v.push(x);
  }
  const [x1, y1, x2, y2] = v as [number, number, number, number];
  const len = Math.hypot(x2 - x1, y2 - y1);
  if (len < MIN_WALL_M) return { ok: false, field: 'x2', message: `The wall is ${len.toFixed(3)} m long: its ends must be at least ${MIN_WALL_M} m apart` };
  return { ok: true, wall: [x1, y1, x2, y2] };
}
