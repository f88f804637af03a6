/**
 * A ROS map_server map as a rumbo scene: the occupied cells become the simulator's walls,
 * the free cells are where the start and goal may be.
 *
 * Walls: the outline of the occupied cells (./outline.ts): closed loops along the cell edges
 * between occupied and not-occupied cells, straight runs merged into one segment (a 5 m wall
 * 3 cells thick is 4 segments, not 600 edges) and staircases simplified to within a cell.
 * Rays and the robot's body meet the outline the map draws, and the simulator's spatial
 * index keeps ray casting about as fast as on a drawn scene (`rumbo bench sim`). Unknown cells are neither walls nor free: rays
 * pass through them, and start/goal may not be on them. The origin's yaw rotates the map
 * about its lower-left corner (map_server's convention).
 *
 * Start and goal, unless given: the start is the free cell farthest from anything not free
 * (occupied, unknown, off the map) in the largest region the robot fits in, facing world +x; the
 * goal is, among the cells of that region at least half the longest path away from the
 * start (4-connected, through cells the robot fits in), the one with the most clearance.
 */
import type { Point2, Pose2 } from '../../core/pose.js';
import { DEFAULT_ROBOT } from '../../core/params.js';
import type { OccupancyGrid } from '../../core/types.js';
import { distanceTransform } from '../../core/distance-transform.js';
import { parseScene } from '../scene/parse.js';
import { MAX_WALLS } from '../../core/limits.js';
import type { Scene } from '../../scene/types.js';
import { formatSceneError } from '../scene/errors.js';
import { MapFormatError, type MapServerMeta } from './map-server.js';
import { traceOutline } from './outline.js';

export { traceOutline };

/** Clearance beyond the robot's radius for picked start/goal cells [m]. */
const PICK_MARGIN_M = 0.1;

export type CellClass = 'occupied' | 'free' | 'unknown';

/** How a grid value reads in `mode`: trinary/scale give 100/0 at the thresholds; raw is the value itself. */
export function classifier(meta: Pick<MapServerMeta, 'mode' | 'occupiedThresh' | 'freeThresh'>): (v: number) => CellClass {
  if (meta.mode === 'raw') {
    const occ = meta.occupiedThresh * 100;
    const free = meta.freeThresh * 100;
    return (v) => (v < 0 ? 'unknown' : v > occ ? 'occupied' : v < free ? 'free' : 'unknown');
  }
  return (v) => (v === 100 ? 'occupied' : v === 0 ? 'free' : 'unknown');
}

export interface MapSceneOptions {
  /** Start pose in the world frame; default: picked (see the module comment). */
  start?: Pose2;
  /** Goal in the world frame; default: picked. */
  goal?: Point2;
  name?: string;
  seed?: number;
  /** The map's origin yaw [rad] (map_server's origin[2]); default 0. */
  yaw?: number;
  /** What counts as occupied and free (default trinary with map_server's thresholds). */
  meta?: Pick<MapServerMeta, 'mode' | 'occupiedThresh' | 'freeThresh'>;
}

export interface MapScene {
  scene: Scene;
  /** Whether start and goal came from the caller or were picked here. */
  picked: { start: boolean; goal: boolean };
  counts: { occupied: number; free: number; unknown: number };
}

/** Every cell as occupied / free / unknown: the occupied and the not-free masks, and the counts. */
function classifyCells(grid: OccupancyGrid, classify: ReturnType<typeof classifier>): { occupied: Uint8Array; notFree: Uint8Array; counts: MapScene['counts'] } {
  const n = grid.width * grid.height;
  const occupied = new Uint8Array(n);
  const notFree = new Uint8Array(n);
  const counts = { occupied: 0, free: 0, unknown: 0 };
  for (let i = 0; i < n; i++) {
    const k = classify(grid.data[i]!);
    counts[k]++;
    if (k === 'occupied') occupied[i] = 1;
    if (k !== 'free') notFree[i] = 1;
  }
  return { occupied, notFree, counts };
}

/**
 * Builds the scene; throws MapFormatError naming what is wrong (no free space, a start on
 * an occupied cell, …). `where` prefixes messages (the file name).
 */
export function sceneFromMap(grid: OccupancyGrid, o: MapSceneOptions = {}, where = 'map'): MapScene {
  const { width, height, resolution: res } = grid;
  const classify = classifier(o.meta ?? { mode: 'trinary', occupiedThresh: 0.65, freeThresh: 0.196 });
  const { occupied, notFree, counts } = classifyCells(grid, classify);
  if (counts.free === 0) throw new MapFormatError(`${where}: no free cell: nothing to drive in`);

  const yaw = o.yaw ?? 0;
  const c = Math.cos(yaw);
  const s = Math.sin(yaw);
  const toWorld = (gx: number, gy: number): Point2 => {
    const lx = gx * res;
    const ly = gy * res;
    return { x: grid.originX + c * lx - s * ly, y: grid.originY + s * lx + c * ly };
  };
  const toCell = (p: Point2): { col: number; row: number } => {
    const dx = p.x - grid.originX;
    const dy = p.y - grid.originY;
    return { col: Math.floor((c * dx + s * dy) / res), row: Math.floor((-s * dx + c * dy) / res) };
  };
  const walls = traceOutline(occupied, width, height).map(([x1, y1, x2, y2]) => {
    const a = toWorld(x1, y1);
    const b = toWorld(x2, y2);
    return [a.x, a.y, b.x, b.y] as [number, number, number, number];
  });
  // Before the clearance pass: a speckled map is refused for what the user can change.
  if (walls.length > MAX_WALLS) {
    throw new MapFormatError(`${where}: its occupied cells trace into ${walls.length} walls, more than rumbo takes (${MAX_WALLS}); crop the map or lower its resolution`);
  }

  // Clearance of every cell [m]: distance to the nearest not-free cell's edge. Off the
  // map counts as not free, so the grid gets a one-cell not-free border first.
  const W = width + 2;
  const H = height + 2;
  const seeds = new Uint8Array(W * H).fill(1);
  for (let r = 0; r < height; r++) for (let q = 0; q < width; q++) seeds[(r + 1) * W + q + 1] = notFree[r * width + q]!;
  const dist = distanceTransform(seeds, W, H);
  const clearance = (col: number, row: number): number => (dist[(row + 1) * W + col + 1]! - 0.5) * res;
  const robotRadius = DEFAULT_ROBOT.bodyRadius;

  const check = (p: Point2, what: string): void => {
    const { col, row } = toCell(p);
    const at = `${what} (${p.x}, ${p.y})`;
    if (col < 0 || row < 0 || col >= width || row >= height) throw new MapFormatError(`${where}: ${at} is outside the map`);
    const k = classify(grid.data[row * width + col]!);
    if (k !== 'free') throw new MapFormatError(`${where}: ${at} is on an ${k} cell; it must be in free space`);
    const cl = clearance(col, row);
    if (cl < robotRadius) throw new MapFormatError(`${where}: ${at} is ${Math.max(0, cl).toFixed(2)} m from the nearest non-free cell, less than the robot's ${robotRadius} m radius`);
  };
  if (o.start) check(o.start, '--start');
  if (o.goal) check(o.goal, '--goal');

  let start = o.start;
  let goal = o.goal;
  if (!start || !goal) {
    const fits = robotRadius + PICK_MARGIN_M;
    const picked = pickStartGoal(width, height, (q, r) => clearance(q, r), fits, start ? toCell(start) : null);
    if (!picked) throw new MapFormatError(`${where}: no free place ${fits.toFixed(2)} m from every wall and unknown cell for the robot; give --start and --goal`);
    const centre = (cell: { col: number; row: number }): Point2 => toWorld(cell.col + 0.5, cell.row + 0.5);
    start ??= { ...centre(picked.start), theta: 0 };
    if (!goal) {
      if (!picked.goal) throw new MapFormatError(`${where}: no free place reachable from the start to put a goal; give --goal`);
      goal = centre(picked.goal);
    }
  }
  const round = (x: number): number => Math.round(x * 1e6) / 1e6;
  const r = parseScene({
    format: 'rumbo-scene',
    version: 1,
    name: o.name ?? 'ROS map',
    walls,
    start: { x: round(start.x), y: round(start.y), theta: round(start.theta) },
    goal: { x: round(goal.x), y: round(goal.y) },
    ...(o.seed !== undefined ? { seed: o.seed } : {}),
  });
  if (!r.ok) throw new MapFormatError(`${where}: ${r.errors.slice(0, 2).map(formatSceneError).join('; ')}`);
  return { scene: r.scene, picked: { start: !o.start, goal: !o.goal }, counts };
}

/**
 * The start: the roomiest cell of the largest 4-connected region of cells with clearance ≥
 * `fits` (or the given start's region). The goal: the roomiest cell of that region at least
 * half the region's longest BFS path from the start.
 */
function pickStartGoal(
  width: number,
  height: number,
  clearance: (col: number, row: number) => number,
  fits: number,
  given: { col: number; row: number } | null,
): { start: { col: number; row: number }; goal: { col: number; row: number } | null } | null {
  const n = width * height;
  const ok = new Uint8Array(n);
  const cl = new Float32Array(n);
  for (let r = 0; r < height; r++)
    for (let q = 0; q < width; q++) {
      const v = clearance(q, r);
      cl[r * width + q] = v;
      if (v >= fits) ok[r * width + q] = 1;
    }
  const region = new Int32Array(n).fill(-1);
  const queue = new Int32Array(n);
  /** BFS from `seed` over ok cells; labels `region`, fills `depth` when given; returns the cells reached. */
  const bfs = (seed: number, label: number, depth?: Int32Array): number => {
    let head = 0;
    let tail = 0;
    queue[tail++] = seed;
    region[seed] = label;
    if (depth) depth[seed] = 0;
    while (head < tail) {
      const i = queue[head++]!;
      const q = i % width;
      const nb = [q > 0 ? i - 1 : -1, q < width - 1 ? i + 1 : -1, i - width, i + width];
      for (const j of nb) {
        if (j < 0 || j >= n || !ok[j] || region[j] === label) continue;
        region[j] = label;
        if (depth) depth[j] = depth[i]! + 1;
        queue[tail++] = j;
      }
    }
    return tail;
  };

  let startCell = -1;
  if (given) {
    startCell = given.row * width + given.col;
  } else {
    // Largest region, then its roomiest cell.
    let best = -1;
    let bestSize = 0;
    let label = 0;
    for (let i = 0; i < n; i++) {
      if (!ok[i] || region[i]! >= 0) continue;
      const size = bfs(i, label);
      if (size > bestSize) {
        bestSize = size;
        best = label;
      }
      label++;
    }
    if (best < 0) return null;
    for (let i = 0; i < n; i++) if (region[i] === best && (startCell < 0 || cl[i]! > cl[startCell]!)) startCell = i;
  }
  const cellOf = (i: number): { col: number; row: number } => ({ col: i % width, row: Math.floor(i / width) });
  if (!ok[startCell]) {
    // A given start with less room than `fits`: it still needs a goal it can reach.
    ok[startCell] = 1;
  }
  const depth = new Int32Array(n).fill(-1);
  region.fill(-1);
  const reached = bfs(startCell, 0, depth);
  let far = 0;
  for (let k = 0; k < reached; k++) far = Math.max(far, depth[queue[k]!]!);
  let goalCell = -1;
  for (let k = 0; k < reached; k++) {
    const i = queue[k]!;
    if (i === startCell || depth[i]! * 2 < far) continue;
    if (goalCell < 0 || cl[i]! > cl[goalCell]!) goalCell = i;
  }
  return { start: cellOf(startCell), goal: goalCell >= 0 ? cellOf(goalCell) : null };
}
