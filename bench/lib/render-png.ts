/**
 * A small PNG renderer for runs (Node only, pngjs): the scene's walls, start and goal,
 * room labels as dots, and any number of trajectories in colour. World frame, +y up.
 */
import { writeFileAtomic } from '../../src/io/files/node.js';
import { PNG } from 'pngjs';
import type { Point2 } from '../../src/core/pose.js';
import type { Scene } from '../../src/scene/types.js';
import { sceneBounds } from '../../src/scene/walls.js';

export interface Layer {
  points: readonly Point2[];
  rgb: [number, number, number];
  /** Line width [px]. */
  width?: number;
}

export function renderRun(scene: Scene, layers: Layer[], file: string, pxPerM = 60): void {
  let { minX, minY, maxX, maxY } = sceneBounds(scene);
  const pad = 0.3;
  minX -= pad;
  minY -= pad;
  maxX += pad;
  maxY += pad;
  const W = Math.ceil((maxX - minX) * pxPerM);
  const H = Math.ceil((maxY - minY) * pxPerM);
  const png = new PNG({ width: W, height: H });
  png.data.fill(255);
  const px = (x: number, y: number): [number, number] => [(x - minX) * pxPerM, (maxY - y) * pxPerM];
  const dot = (cx: number, cy: number, r: number, rgb: [number, number, number]): void => {
    for (let y = Math.floor(cy - r); y <= Math.ceil(cy + r); y++)
      for (let x = Math.floor(cx - r); x <= Math.ceil(cx + r); x++) {
        if (x < 0 || y < 0 || x >= W || y >= H || (x - cx) ** 2 + (y - cy) ** 2 > r * r) continue;
        const i = 4 * (y * W + x);
        png.data[i] = rgb[0];
        png.data[i + 1] = rgb[1];
        png.data[i + 2] = rgb[2];
        png.data[i + 3] = 255;
      }
  };
  const line = (a: Point2, b: Point2, w: number, rgb: [number, number, number]): void => {
    const [ax, ay] = px(a.x, a.y);
    const [bx, by] = px(b.x, b.y);
    const n = Math.max(1, Math.ceil(Math.hypot(bx - ax, by - ay)));
    for (let k = 0; k <= n; k++) dot(ax + ((bx - ax) * k) / n, ay + ((by - ay) * k) / n, w / 2, rgb);
  };
  for (const [x1, y1, x2, y2] of scene.walls) line({ x: x1, y: y1 }, { x: x2, y: y2 }, 3, [0, 0, 0]);
  for (const r of scene.rooms ?? []) {
    const [cx, cy] = px(r.x, r.y);
    dot(cx, cy, 3, [180, 180, 180]);
  }
  for (const l of layers) for (let k = 1; k < l.points.length; k++) line(l.points[k - 1]!, l.points[k]!, l.width ?? 2, l.rgb);
  const [sx, sy] = px(scene.start.x, scene.start.y);
  dot(sx, sy, 0.15 * pxPerM, [40, 160, 40]);
  const [gx, gy] = px(scene.goal.x, scene.goal.y);
  dot(gx, gy, 0.12 * pxPerM, [220, 30, 30]);
  writeFileAtomic(file, PNG.sync.write(png));
}
