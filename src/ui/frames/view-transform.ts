import type { Point2, Pose2 } from '../../core/pose.js';

/** The six numbers of a 2D canvas matrix, as `setTransform(a, b, c, d, e, f)` takes them. */
export type CanvasMatrix = [a: number, b: number, c: number, d: number, e: number, f: number];

/**
 * World [m] ↔ canvas [CSS px]. World is REP-103 (x right, y up on screen); the canvas has y
 * down, so y flips here and nowhere else. `ox, oy` is the world point at the canvas centre.
 * Pure maths (no DOM): the editor, the layers and the e2e helpers all convert through it.
 */
export class ViewTransform {
  /** Pixels per metre. */
  scale: number;
  ox: number;
  oy: number;
  width: number;
  height: number;

  constructor(width = 800, height = 600, scale = 60, ox = 0, oy = 0) {
    this.width = width;
    this.height = height;
    this.scale = scale;
    this.ox = ox;
    this.oy = oy;
  }

  toScreen(x: number, y: number): Point2 {
    return { x: (x - this.ox) * this.scale + this.width / 2, y: (this.oy - y) * this.scale + this.height / 2 };
  }

  toWorld(sx: number, sy: number): Point2 {
    return { x: (sx - this.width / 2) / this.scale + this.ox, y: this.oy - (sy - this.height / 2) / this.scale };
  }

  /** Moves the view by a screen displacement (drag to pan). */
  panBy(dxPx: number, dyPx: number): void {
    this.ox -= dxPx / this.scale;
    this.oy += dyPx / this.scale;
  }

  /** Zooms by `factor` keeping the world point under (sx, sy) fixed (wheel zoom). */
  zoomAt(sx: number, sy: number, factor: number): void {
    const before = this.toWorld(sx, sy);
    this.scale = Math.min(MAX_SCALE, Math.max(MIN_SCALE, this.scale * factor));
    const after = this.toWorld(sx, sy);
    this.ox += before.x - after.x;
    this.oy += before.y - after.y;
  }

  /** Fits a world box into the canvas with a margin [px]. */
  fit(minX: number, minY: number, maxX: number, maxY: number, marginPx = FIT_MARGIN_PX): void {
    const w = Math.max(maxX - minX, MIN_FIT_SIZE_M);
    const h = Math.max(maxY - minY, MIN_FIT_SIZE_M);
    const sx = (this.width - 2 * marginPx) / w;
    const sy = (this.height - 2 * marginPx) / h;
    this.scale = Math.min(MAX_SCALE, Math.max(MIN_SCALE, Math.min(sx, sy)));
    this.ox = (minX + maxX) / 2;
    this.oy = (minY + maxY) / 2;
  }

  /**
   * The canvas matrix that draws coordinates of `frame` (a pose in the world; the world when
   * absent) [m] where toScreen puts them, in device pixels (`dpr` per CSS pixel):
   * screen = T_view · T_frame · p, with y flipped.
   */
  canvasMatrix(dpr: number, frame?: Pose2): CanvasMatrix {
    const s = this.scale * dpr;
    const c = frame ? Math.cos(frame.theta) : 1;
    const sn = frame ? Math.sin(frame.theta) : 0;
    const fx = frame?.x ?? 0;
    const fy = frame?.y ?? 0;
    const tx = (this.width / 2 - this.ox * this.scale) * dpr;
    const ty = (this.height / 2 + this.oy * this.scale) * dpr;
    return [s * c, -s * sn, -s * sn, -s * c, tx + s * fx, ty - s * fy];
  }

  /** The world box visible on the canvas. */
  visible(): { minX: number; minY: number; maxX: number; maxY: number } {
    const a = this.toWorld(0, this.height);
    const b = this.toWorld(this.width, 0);
    return { minX: a.x, minY: a.y, maxX: b.x, maxY: b.y };
  }
}

/** Room left around a fitted box [px]: the markers and the scale bar stay clear of the walls. */
export const FIT_MARGIN_PX = 40;
/** A fitted box is at least this big [m], so a single point does not zoom to the limit. */
export const MIN_FIT_SIZE_M = 0.5;

/** Zoom limits: 2 px/m shows a 400 m building, 2000 px/m shows millimetres. */
export const MIN_SCALE = 2;
export const MAX_SCALE = 2000;
