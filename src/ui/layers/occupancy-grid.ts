import type { OccupancyGrid } from '../../core/types.js';
import { type DrawContext, type Layer2D, setWorldTransform } from './draw-context.js';

/**
 * Grey level of a cell in the ROS map palette (map_server / RViz "map"): free is white-ish 254,
 * occupied black 0, unknown the familiar 205 grey; in between shades by probability.
 */
export function rosMapGrey(value: number): number {
  if (value < 0) return 205;
  return Math.round(254 - (value / 100) * 254);
}

/** RGBA pixels of the grid, rows flipped so row 0 of the image is the top (largest y). */
export function gridToRgba(g: OccupancyGrid, out = new Uint8ClampedArray(g.width * g.height * 4)): Uint8ClampedArray {
  for (let row = 0; row < g.height; row++) {
    const src = row * g.width;
    const dst = (g.height - 1 - row) * g.width;
    for (let col = 0; col < g.width; col++) {
      const v = rosMapGrey(g.data[src + col]!);
      const k = (dst + col) * 4;
      out[k] = v;
      out[k + 1] = v;
      out[k + 2] = v;
      out[k + 3] = g.data[src + col]! < 0 ? 90 : 255;
    }
  }
  return out;
}

let cache: { version: number; canvas: HTMLCanvasElement | OffscreenCanvas } | null = null;

function gridCanvas(g: OccupancyGrid, version: number): HTMLCanvasElement | OffscreenCanvas | null {
  if (cache && cache.version === version) return cache.canvas;
  if (g.width <= 0 || g.height <= 0) return null;
  const c = typeof OffscreenCanvas !== 'undefined' ? new OffscreenCanvas(g.width, g.height) : document.createElement('canvas');
  c.width = g.width;
  c.height = g.height;
  // CPU-backed like the view's canvas: blitting a GPU canvas into a CPU one reads it back every frame.
  const cx = c.getContext('2d', { willReadFrequently: true }) as CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D | null;
  if (!cx) return null;
  const img = cx.createImageData(g.width, g.height);
  gridToRgba(g, img.data);
  cx.putImageData(img, 0, 0);
  cache = { version, canvas: c };
  return c;
}

/** The SLAM occupancy grid, cached as an image until the map changes. */
export const occupancyGridLayer: Layer2D = {
  id: 'occupancy',
  label: 'Occupancy grid',
  defaultOn: true,
  draw(dc: DrawContext) {
    const g = dc.run.grid;
    if (!g) return;
    const img = gridCanvas(g, dc.run.gridVersion);
    if (!img) return;
    const { ctx } = dc;
    setWorldTransform(dc, dc.mapToWorld);
    // World transform flips y; the image is stored top row first, so flip it back.
    ctx.save();
    ctx.translate(g.originX, g.originY + g.height * g.resolution);
    ctx.scale(g.resolution, -g.resolution);
    ctx.imageSmoothingEnabled = false;
    // A little see-through: the background grid and the true walls stay visible under the map.
    ctx.globalAlpha = 0.85;
    ctx.drawImage(img, 0, 0);
    ctx.restore();
  },
  dispose() {
    cache = null;
  },
};
