import type { OccupancyGrid } from '../../src/core/types.js';

/**
 * A hand-made occupancy grid from ASCII art, top row first: '#' occupied (100), '.' free (0),
 * '?' unknown (-1). Cell (0, 0) is the bottom-left character; origin at (0, 0).
 */
export function gridFromAscii(rows: string[], resolution = 0.1): OccupancyGrid {
  const height = rows.length;
  const width = rows[0]!.length;
  const data = new Int8Array(width * height);
  for (let r = 0; r < height; r++) {
    const row = rows[height - 1 - r]!;
    if (row.length !== width) throw new Error(`row ${r} has ${row.length} cells, expected ${width}`);
    for (let c = 0; c < width; c++) {
      const ch = row[c]!;
      data[r * width + c] = ch === '#' ? 100 : ch === '?' ? -1 : 0;
    }
  }
  return { resolution, originX: 0, originY: 0, width, height, data };
}

/** A free w×h [m] box with walls one cell thick all round, plus extra wall rectangles [x0,y0,x1,y1] in metres. */
export function boxGrid(w: number, h: number, res: number, walls: [number, number, number, number][] = [], fill = 0): OccupancyGrid {
  const width = Math.round(w / res);
  const height = Math.round(h / res);
  const data = new Int8Array(width * height).fill(fill);
  const set = (cx: number, cy: number): void => {
    if (cx >= 0 && cy >= 0 && cx < width && cy < height) data[cy * width + cx] = 100;
  };
  for (let x = 0; x < width; x++) {
    set(x, 0);
    set(x, height - 1);
  }
  for (let y = 0; y < height; y++) {
    set(0, y);
    set(width - 1, y);
  }
  for (const [x0, y0, x1, y1] of walls) {
    for (let cy = Math.floor(y0 / res); cy <= Math.floor(y1 / res - 1e-9); cy++)
      for (let cx = Math.floor(x0 / res); cx <= Math.floor(x1 / res - 1e-9); cx++) set(cx, cy);
  }
  return { resolution: res, originX: 0, originY: 0, width, height, data };
}
