/**
 * Do two map parts agree where both have seen? A join of two parts rests on two scans that
 * match; a building that repeats itself (a hall alike under a half turn, its two lanes alike
 * under a shift, twin rooms) lets a scan match at the wrong copy, and a second scan a metre on
 * confirms it there too. The submaps of the two parts saw far more: put them on one another with
 * the join's transform and, at the right place, walls fall on walls; at a lookalike, some of one
 * part's walls stand where the other saw free floor (the hall's end wall where its twin has the
 * open lane, a pillar on the other lane's floor). Counted cell by cell, both ways, for every
 * pair of submaps, one from each part, that overlap.
 */
import { compose, inverse, inverseTransformPoint, type Point2, type Pose2 } from '../../core/pose.js';
import type { GridExtent } from '../../core/types.js';
import { BYTE_TO_MATCH_PROB, type FrozenGrid } from './frozen-grid.js';
import type { MatchGrid } from './match-grid.js';

/** A cell counts as wall above this match value, as free floor below FREE. */
const WALL = 0.65;
const FREE = 0.3;
/**
 * A wall cell agrees when the other map has a wall within this many cells (drift within a
 * submap, and the blur of two passes), and conflicts only when every cell that near was seen free.
 */
const REACH = 2;
/**
 * Two parts disagree when, over the pairs of their submaps that hold the join's place, more than
 * MAX_CONFLICT of the compared wall cells stand on the other's free floor, once at least
 * MIN_COMPARED were compared (fewer say nothing). Of the 50 joins GridSlam made on the shared
 * logs' `kidnap`, `real`, `stall` and `turn` runs (seeds 1–3, `kidnap` 1–5) that put the two
 * ends within 0.2 m and 2° of each other, 49 showed 0–3.7 % (fr079, its people walking by,
 * 0.1–3.7 %); the 50th, 24.5 %, joined a part a wrong join had just bent (Intel `kidnap` seed 3).
 * At lookalikes: that wrong join, 1.6 m along a corridor, 12.6 %; `sim-long` `kidnap` seeds 1
 * and 2, the hall joined to its half-turned twin (19 m off) and one lane to the other (10 m off),
 * each on two scans scoring 0.80–0.92 on walls: 13.8 % and 9.1 %.
 */
const MAX_CONFLICT = 0.06;
const MIN_COMPARED = 200;

const UNSEEN = -1;
const FREE_CELL = 0;
const WALL_CELL = 1;
const OTHER = 2;

/** A map's cells as unseen, free, wall or neither, in its own frame. */
export interface CellMap extends GridExtent {
  cells: Int8Array;
  /** The wall cells' indices, row-major: a long-range map is mostly floor, and only its walls are compared. */
  walls: Int32Array;
}

function wallsOf(cells: Int8Array): Int32Array {
  let n = 0;
  for (let k = 0; k < cells.length; k++) if (cells[k] === WALL_CELL) n++;
  const walls = new Int32Array(n);
  n = 0;
  for (let k = 0; k < cells.length; k++) if (cells[k] === WALL_CELL) walls[n++] = k;
  return walls;
}

function extentOf(g: GridExtent): GridExtent {
  return { resolution: g.resolution, originX: g.originX, originY: g.originY, width: g.width, height: g.height };
}

function classify(p: number): number {
  return p > WALL ? WALL_CELL : p < FREE ? FREE_CELL : OTHER;
}

/** The cells of a live grid's match field (`seen` NaN where never observed). */
export function cellMapOf(g: MatchGrid): CellMap {
  const cells = new Int8Array(g.width * g.height);
  for (let k = 0; k < cells.length; k++) {
    const unseen = g.seen ? Number.isNaN(g.seen[k]!) : g.values[k] === Math.fround(g.outside);
    cells[k] = unseen ? UNSEEN : classify(g.values[k]!);
  }
  return { ...extentOf(g), cells, walls: wallsOf(cells) };
}

/** The cells of a finished submap's bytes (0 = never observed). */
export function cellMapOfFrozen(f: FrozenGrid): CellMap {
  const cells = new Int8Array(f.width * f.height);
  for (let k = 0; k < cells.length; k++) cells[k] = f.data[k] === 0 ? UNSEEN : classify(BYTE_TO_MATCH_PROB[f.data[k]!]!);
  return { ...extentOf(f), cells, walls: wallsOf(cells) };
}

export interface MapAgreement {
  /** Wall cells of either map that land on the other's walls. */
  agree: number;
  /** Wall cells of either map that land where the other saw only free floor. */
  conflict: number;
}

/** Whether the comparison says the maps disagree (see MAX_CONFLICT). */
export function mapsDisagree(a: MapAgreement): boolean {
  const n = a.agree + a.conflict;
  return n >= MIN_COMPARED && a.conflict > MAX_CONFLICT * n;
}

/** What `onto` holds within REACH cells of cell (u, v): a wall, only seen free floor, or neither. */
function around(onto: CellMap, u: number, v: number): number {
  const w = onto.width;
  if (u >= REACH && v >= REACH && u + REACH < w && v + REACH < onto.height) {
    // Inside the map: no bounds to check, and the cell itself first (a wall on a wall is the usual answer).
    const cells = onto.cells;
    if (cells[v * w + u] === WALL_CELL) return WALL_CELL;
    let free = 0;
    for (let j = v - REACH; j <= v + REACH; j++) {
      for (let k = j * w + u - REACH, end = k + 2 * REACH; k <= end; k++) {
        const c = cells[k]!;
        if (c === WALL_CELL) return WALL_CELL;
        if (c === FREE_CELL) free++;
      }
    }
    return free === (2 * REACH + 1) * (2 * REACH + 1) ? FREE_CELL : OTHER;
  }
  let free = 0;
  for (let j = v - REACH; j <= v + REACH; j++) {
    for (let i = u - REACH; i <= u + REACH; i++) {
      const c = i < 0 || j < 0 || i >= onto.width || j >= onto.height ? UNSEEN : onto.cells[j * onto.width + i]!;
      if (c === WALL_CELL) return WALL_CELL;
      if (c === FREE_CELL) free++;
    }
  }
  return free === (2 * REACH + 1) * (2 * REACH + 1) ? FREE_CELL : OTHER;
}

/** The wall cells of `from` (its frame) read in `onto`, `T` taking `from`'s frame into `onto`'s. */
function wallsOnto(from: CellMap, onto: CellMap, T: Pose2, out: MapAgreement): void {
  const c = Math.cos(T.theta), s = Math.sin(T.theta);
  const r = from.resolution;
  const inv = 1 / onto.resolution;
  for (let q = 0; q < from.walls.length; q++) {
    const k = from.walls[q]!;
    const i = k % from.width;
    const j = (k - i) / from.width;
    const x = from.originX + (i + 0.5) * r, y = from.originY + (j + 0.5) * r;
    const u = Math.floor((T.x + c * x - s * y - onto.originX) * inv);
    const v = Math.floor((T.y + s * x + c * y - onto.originY) * inv);
    const there = around(onto, u, v);
    if (there === WALL_CELL) out.agree++;
    else if (there === FREE_CELL) out.conflict++;
  }
}

/**
 * How two maps agree when `bToA` (map b's frame into map a's) places one on the other: wall
 * cells of each that fall on the other's walls, and that fall on its free floor.
 */
export function mapAgreement(a: CellMap, b: CellMap, bToA: Pose2): MapAgreement {
  const out = { agree: 0, conflict: 0 };
  wallsOnto(b, a, bToA, out);
  wallsOnto(a, b, inverse(bToA), out);
  return out;
}

/** A map (its cells built when first needed), where it lies, and the pose of its frame in a common one. */
export interface PlacedMap {
  extent: GridExtent;
  toCommon: Pose2;
  cells: () => CellMap;
}

/** Whether the map's extent holds the point `at` (common frame). */
function holds(m: PlacedMap, at: Point2): boolean {
  const f = m.extent;
  const { x, y } = inverseTransformPoint(m.toCommon, at);
  return x >= f.originX && y >= f.originY && x <= f.originX + f.width * f.resolution && y <= f.originY + f.height * f.resolution;
}

/**
 * Agreement, summed over every pair of maps (one from each side) that both hold the point `at`
 * (common frame): where a join puts two parts together, before the optimiser has spread its
 * correction, only near the join does drift not explain a disagreement (ACES `kidnap` seed 4's
 * true join: 0.4 % there, 25 % over the whole parts, 100 m of corridors each side).
 */
export function agreementAt(a: readonly PlacedMap[], b: readonly PlacedMap[], at: Point2): MapAgreement {
  const sum = { agree: 0, conflict: 0 };
  const nearA = a.filter((m) => holds(m, at)).map((m) => ({ m, cells: m.cells() }));
  const nearB = b.filter((m) => holds(m, at)).map((m) => ({ m, cells: m.cells() }));
  for (const { m: ma, cells: ca } of nearA) {
    const toA = inverse(ma.toCommon);
    for (const { m: mb, cells: cb } of nearB) {
      const r = mapAgreement(ca, cb, compose(toA, mb.toCommon));
      sum.agree += r.agree;
      sum.conflict += r.conflict;
    }
  }
  return sum;
}
