/**
 * Generated narrow scenes, seeded: goals behind passages a little wider than the robot, drawn
 * the way a user would draw a flat (docs/planners.md "Narrow passages"). Families:
 * - `narrow-maze`: a serpentine of corridors, each narrowed once by a wall across it with one
 *   gap, at up to 25° from square, the gap anywhere along it or against a corridor wall;
 * - `narrow-doors`: three rooms in a row, their dividing walls slanted, one door in each,
 *   anywhere along the wall or in a corner;
 * - `narrow-furniture`: a room split by a row of cabinets and sofas with one gap between two
 *   of them (or a piece and the wall), and sometimes a gap too narrow for the robot as a decoy;
 * - `narrow-clutter`: a room split by a fence of 5 cm posts with one gap, chairs (four 5 cm
 *   legs) on both sides;
 * - `narrow-closed`: a room in a corner of another whose only openings are 0.25 m gaps, the
 *   robot on one side and the goal on the other: truly unreachable.
 * Passage widths are drawn from NARROW_WIDTH_RANGE, or are 0.45 m with a `-045` name; the
 * start heading is random, so the map frame (the start's) meets every wall at an angle.
 * Names: `<family>[-045][:<layout seed>]` (`narrow-doors-045:7`); the layout seed is also the
 * scene's noise seed.
 */
import type { Point2 } from '../core/pose.js';
import { Rng } from '../core/rng.js';
import { makeScene } from './defaults.js';
import { furniture, clutter, closedRoom, type NarrowLayout } from './narrow-rooms.js';
import type { Scene, Wall } from './types.js';
import { box, hWall, wallWithGap } from './walls.js';

export interface NarrowScenario {
  name: string;
  scene: Scene;
  /** Whether the goal can be reached (not in the closed family). */
  reachable: boolean;
  /** Width of the passages the goal lies behind [m] (of the widest gap, in the closed family). */
  passageM: number;
}

export type { NarrowLayout } from './narrow-rooms.js';

/** Passage widths [m] drawn for the ordinary families: from just over 1.6 robot diameters to a narrow door. */
export const NARROW_WIDTH_RANGE: readonly [number, number] = [0.5, 0.8];
/** The passage width of the `-045` variants [m]: 7.5 cm a side for the 0.30 m robot. */
export const NARROW_TIGHT_WIDTH = 0.45;
/** The gaps of `narrow-closed` [m]: narrower than the robot. */
export const CLOSED_GAP_WIDTH = 0.25;

type Builder = (rng: Rng, width: number) => NarrowLayout;

const FAMILIES: Record<string, Builder> = {
  'narrow-maze': serpentine,
  'narrow-doors': doorways,
  'narrow-furniture': furniture,
  'narrow-clutter': clutter,
  'narrow-closed': closedRoom,
};

export const NARROW_FAMILY_NAMES: readonly string[] = Object.freeze(Object.keys(FAMILIES));

/** The narrow set of `rumbo bench planners`, in table order. */
export const NARROW_SET: readonly string[] = Object.freeze([
  'narrow-maze',
  'narrow-doors',
  'narrow-furniture',
  'narrow-clutter',
  'narrow-maze-045',
  'narrow-doors-045',
  'narrow-furniture-045',
  'narrow-clutter-045',
  'narrow-closed',
]);

const NAME = /^(narrow-[a-z]+?)(-045)?(?::(\d{1,10}))?$/;

export function isNarrowName(name: string): boolean {
  const m = NAME.exec(name);
  return !!m && m[1]! in FAMILIES && !(m[2] && m[1] === 'narrow-closed') && (m[3] === undefined || Number(m[3]) <= 0xffffffff);
}

/** The scene called `name` (`narrow-doors`, `narrow-doors-045:7`, …), or undefined if there is none. */
export function narrowScenario(name: string, seedOverride?: number): NarrowScenario | undefined {
  if (!isNarrowName(name)) return undefined;
  const m = NAME.exec(name)!;
  const family = m[1]!;
  const seed = seedOverride ?? (m[3] !== undefined ? Number(m[3]) : 1);
  // Each family its own stream, so that seed k does not draw the same width in every family.
  const rng = new Rng((seed + Object.keys(FAMILIES).indexOf(family) * 0x9e3779b9) >>> 0);
  const width = family === 'narrow-closed' ? CLOSED_GAP_WIDTH : m[2] ? NARROW_TIGHT_WIDTH : Math.round(rng.uniform(...NARROW_WIDTH_RANGE) * 1000) / 1000;
  const layout = FAMILIES[family]!(rng, width);
  const theta = rng.uniform(-Math.PI, Math.PI);
  const label = `${family}${m[2] ?? ''}:${seed}`;
  const scene = makeScene({
    name: `${label} (${layout.reachable ? 'passages' : 'gaps'} of ${width.toFixed(2)} m)`,
    walls: layout.walls,
    start: { x: layout.start.x, y: layout.start.y, theta },
    goal: layout.goal,
    seed,
  });
  return { name: label, scene, reachable: layout.reachable, passageM: width };
}

/**
 * A wall from a to b with a gap of `w`: anywhere along it, or (one time in three) against one
 * of its ends. `cosToSide` is the cosine of the angle between the wall and the normal of the
 * wall its ends stand on: against an end the gap is lengthened so that the passage between its
 * edge and that wall is still `w`.
 */
export function wallWithPassage(rng: Rng, a: Point2, b: Point2, w: number, cosToSide: number): Wall[] {
  const L = Math.hypot(b.x - a.x, b.y - a.y);
  if (rng.chance(1 / 3)) {
    const g = w / cosToSide;
    return wallWithGap(a, b, rng.chance(0.5) ? 0 : L - g, g);
  }
  return wallWithGap(a, b, rng.uniform(0.08, L - w - 0.08), w);
}

/** 4–5 corridors of 1.0–1.3 m, 5–6.5 m long, joined at alternate ends; each narrowed once. */
function serpentine(rng: Rng, w: number): NarrowLayout {
  const n = rng.int(4, 5);
  const cw = rng.uniform(1.0, 1.3);
  const L = rng.uniform(5, 6.5);
  const H = n * cw;
  const walls: Wall[] = [...box(0, 0, L, H)];
  for (let k = 1; k < n; k++) walls.push(...(k % 2 === 1 ? hWall(k * cw, 0, L - cw) : hWall(k * cw, cw, L)));
  for (let k = 0; k < n; k++) {
    // Clear of the openings at both ends by 0.6 m, slant included.
    const alpha = rng.uniform(-0.44, 0.44);
    const dx = (Math.tan(alpha) * cw) / 2;
    const xc = rng.uniform(cw + 0.6 + Math.abs(dx), L - cw - 0.6 - Math.abs(dx));
    walls.push(...wallWithPassage(rng, { x: xc - dx, y: k * cw }, { x: xc + dx, y: (k + 1) * cw }, w, Math.cos(alpha)));
  }
  const lastGoesRight = (n - 1) % 2 === 0;
  return { walls, start: { x: 0.6, y: cw / 2 }, goal: { x: lastGoesRight ? L - 0.6 : 0.6, y: H - cw / 2 }, reachable: true };
}

/** Three rooms of 2.4–3 m by 3–3.6 m in a row; the two dividing walls lean by up to 0.4 m, one door each. */
function doorways(rng: Rng, w: number): NarrowLayout {
  const H = rng.uniform(3, 3.6);
  const xs = [0];
  for (let i = 0; i < 3; i++) xs.push(xs[i]! + rng.uniform(2.4, 3));
  const walls: Wall[] = [...box(0, 0, xs[3]!, H)];
  for (let i = 1; i < 3; i++) {
    const a = { x: xs[i]! + rng.uniform(-0.4, 0.4), y: 0 };
    const b = { x: xs[i]! + rng.uniform(-0.4, 0.4), y: H };
    walls.push(...wallWithPassage(rng, a, b, w, H / Math.hypot(b.x - a.x, H)));
  }
  const start = { x: rng.uniform(0.6, xs[1]! - 1), y: rng.uniform(0.6, H - 0.6) };
  const goal = { x: rng.uniform(xs[2]! + 1, xs[3]! - 0.6), y: rng.uniform(0.6, H - 0.6) };
  return { walls, start, goal, reachable: true };
}
