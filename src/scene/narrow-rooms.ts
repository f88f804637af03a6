/**
 * The room families of the narrow scenes (src/scene/narrow.ts): furniture, clutter and the
 * closed room. Each builder returns walls, start, goal and whether the goal can be reached;
 * by construction the only ways to the goal are passages of exactly the width asked for.
 */
import type { Point2 } from '../core/pose.js';
import type { Rng } from '../core/rng.js';
import type { Wall } from './types.js';
import { box, post } from './walls.js';

export interface NarrowLayout {
  walls: Wall[];
  start: Point2;
  goal: Point2;
  reachable: boolean;
}

/** A chair leg or a fence post [m]. */
const LEG = 0.05;
/** Fence posts leave at most this between them [m]: under the robot's 0.30 m, and under what the planner looks at twice. */
const FENCE_GAP = 0.19;

/**
 * A 4.5–5.5 × 4–5 m room split across by 4–5 cabinets and sofas (0.4–0.8 m deep, their fronts
 * out of line by up to 0.3 m), touching each other and the walls except at one gap of `w`, and
 * half the time at a decoy gap of 0.15–0.3 m the robot cannot pass.
 */
export function furniture(rng: Rng, w: number): NarrowLayout {
  const W = rng.uniform(4.5, 5.5);
  const H = rng.uniform(4, 5);
  const walls: Wall[] = [...box(0, 0, W, H)];
  const n = rng.int(4, 5);
  const gaps = new Array<number>(n + 1).fill(0);
  const real = rng.int(0, n);
  gaps[real] = w;
  if (rng.chance(0.5)) gaps[(real + rng.int(1, n)) % (n + 1)] = rng.uniform(0.15, 0.3);
  const weights = Array.from({ length: n }, () => rng.uniform(1, 2));
  const total = W - gaps.reduce((a, b) => a + b, 0);
  const sum = weights.reduce((a, b) => a + b, 0);
  const Y = H / 2;
  let x = gaps[0]!;
  for (let i = 0; i < n; i++) {
    const wi = (weights[i]! / sum) * total;
    const d = rng.uniform(0.4, 0.8);
    const yc = Y + rng.uniform(-0.15, 0.15);
    walls.push(...box(x, yc - d / 2, x + wi, yc + d / 2));
    x += wi + gaps[i + 1]!;
  }
  const start = { x: rng.uniform(0.6, W - 0.6), y: rng.uniform(0.6, Y - 0.9) };
  const goal = { x: rng.uniform(0.6, W - 0.6), y: rng.uniform(Y + 0.9, H - 0.6) };
  return { walls, start, goal, reachable: true };
}

/** Posts of LEG along y = Y from x = a to x = b, the gaps between them (and to a and b) equal and at most FENCE_GAP. */
function fence(a: number, b: number, Y: number): Wall[] {
  const L = b - a;
  if (L <= 0) return [];
  const m = Math.ceil((L - FENCE_GAP) / (FENCE_GAP + LEG));
  if (m <= 0) return [];
  const g = (L - m * LEG) / (m + 1);
  const out: Wall[] = [];
  for (let i = 0; i < m; i++) out.push(...post(a + g * (i + 1) + LEG * (i + 0.5), Y, LEG));
  return out;
}

/**
 * A 4.5–5.5 m square-ish room split by a fence of 5 cm posts with one gap of `w` (against a
 * wall one time in four), and 2–4 chairs — four 5 cm legs 0.38–0.48 m apart, turned any way —
 * kept more than `w` from everything else so that no passage they make is the narrowest.
 */
export function clutter(rng: Rng, w: number): NarrowLayout {
  const W = rng.uniform(4.5, 5.5);
  const H = rng.uniform(4.5, 5.5);
  const Y = H / 2 + rng.uniform(-0.3, 0.3);
  const walls: Wall[] = [...box(0, 0, W, H)];
  const r = rng.next();
  const g0 = r < 0.125 ? 0 : r < 0.25 ? W - w : rng.uniform(0.4, W - w - 0.4);
  // The posts either side of the gap stand exactly at its edges.
  if (g0 > 0) walls.push(...fence(0, g0 - LEG, Y), ...post(g0 - LEG / 2, Y, LEG));
  if (g0 + w < W) walls.push(...post(g0 + w + LEG / 2, Y, LEG), ...fence(g0 + w + LEG, W, Y));
  const start = { x: rng.uniform(0.6, W - 0.6), y: rng.uniform(0.6, Y - 0.8) };
  const goal = { x: rng.uniform(0.6, W - 0.6), y: rng.uniform(Y + 0.8, H - 0.6) };
  const gap = { x: g0 + w / 2, y: Y };
  const chairs: { c: Point2; r: number }[] = [];
  const want = rng.int(2, 4);
  for (let tries = 0; tries < 60 && chairs.length < want; tries++) {
    const s = rng.uniform(0.38, 0.48);
    const rad = (s * Math.SQRT2) / 2 + LEG;
    const keep = w + 0.05 + rad;
    const c = { x: rng.uniform(keep, W - keep), y: rng.uniform(keep, H - keep) };
    const clear =
      Math.abs(c.y - Y) >= keep &&
      Math.hypot(c.x - gap.x, c.y - gap.y) >= keep + 0.6 &&
      Math.hypot(c.x - start.x, c.y - start.y) >= rad + 0.6 &&
      Math.hypot(c.x - goal.x, c.y - goal.y) >= rad + 0.6 &&
      chairs.every((o) => Math.hypot(c.x - o.c.x, c.y - o.c.y) >= keep + o.r);
    if (!clear) continue;
    chairs.push({ c, r: rad });
    const phi = rng.uniform(0, Math.PI / 2);
    for (const [u, v] of [[1, 1], [1, -1], [-1, 1], [-1, -1]] as const) {
      const lx = (u * s) / 2;
      const ly = (v * s) / 2;
      walls.push(...post(c.x + lx * Math.cos(phi) - ly * Math.sin(phi), c.y + lx * Math.sin(phi) + ly * Math.cos(phi), LEG));
    }
  }
  return { walls, start, goal, reachable: true };
}

/** The wall a→b with gaps of `w` starting at `starts` (sorted, metres along the wall, not overlapping). */
function wallWithGaps(a: Point2, b: Point2, starts: readonly number[], w: number): Wall[] {
  const L = Math.hypot(b.x - a.x, b.y - a.y);
  const at = (t: number): [number, number] => [a.x + ((b.x - a.x) * t) / L, a.y + ((b.y - a.y) * t) / L];
  const out: Wall[] = [];
  let from = 0;
  for (const u of [...starts, L]) {
    if (u - from > 1e-9) out.push([...at(from), ...at(u)]);
    from = u + w;
  }
  return out;
}

/**
 * A 5–6 × 4–5 m room with a 1.6–2.2 m room in one of its corners whose two inner walls have
 * 1–3 gaps of `w` between them (against a corner one time in three, never both at the corner
 * they share); the robot outside and the goal inside, or (two times in five) the other way round.
 */
export function closedRoom(rng: Rng, w: number): NarrowLayout {
  const W = rng.uniform(5, 6);
  const H = rng.uniform(4, 5);
  const a = rng.uniform(1.6, 2.2);
  const b = rng.uniform(1.6, 2.2);
  const right = rng.chance(0.5);
  const top = rng.chance(0.5);
  const x = right ? W - a : a;
  const y = top ? H - b : b;
  const y0 = top ? H - b : 0;
  const x0 = right ? W - a : 0;
  // Both inner walls run from the outer wall to the corner they share.
  const vA = { x, y: top ? H : 0 };
  const hA = { x: right ? W : 0, y };
  const corner = { x, y };
  const n = rng.int(1, 3);
  const onV = Array.from({ length: n }, () => rng.chance(0.5));
  const walls: Wall[] = [...box(0, 0, W, H)];
  let cornerTaken = false;
  for (const [from, len, mine] of [[vA, b, onV.filter((v) => v).length], [hA, a, onV.filter((v) => !v).length]] as const) {
    const starts: number[] = [];
    for (let k = 0; k < mine; k++) {
      const slot = (len - w) / mine;
      let u = slot * k + rng.uniform(0.05, Math.max(0.06, slot - w - 0.05));
      if (k === 0 && rng.chance(1 / 3)) u = 0;
      if (k === mine - 1 && !cornerTaken && rng.chance(1 / 3)) {
        u = len - w;
        cornerTaken = true;
      }
      starts.push(Math.max(0, Math.min(len - w, u)));
    }
    walls.push(...wallWithGaps(from, corner, starts.sort((p, q) => p - q), w));
  }
  const inside = { x: x0 + a / 2, y: y0 + b / 2 };
  const outside = { x: right ? rng.uniform(0.6, W - a - 0.8) : rng.uniform(a + 0.8, W - 0.6), y: rng.uniform(0.6, H - 0.6) };
  // A cabinet somewhere outside, clear of the small room, the walls and the robot's and goal's places.
  for (let tries = 0; tries < 30; tries++) {
    const c = { x: rng.uniform(0.9, W - 0.9), y: rng.uniform(0.9, H - 0.9) };
    const inRoomX = right ? c.x > W - a - 0.9 : c.x < a + 0.9;
    const inRoomY = top ? c.y > H - b - 0.9 : c.y < b + 0.9;
    if ((inRoomX && inRoomY) || Math.hypot(c.x - outside.x, c.y - outside.y) < 1) continue;
    walls.push(...box(c.x - 0.25, c.y - 0.2, c.x + 0.25, c.y + 0.2));
    break;
  }
  const robotInside = rng.chance(0.4);
  return { walls, start: robotInside ? inside : outside, goal: robotInside ? outside : inside, reachable: false };
}
