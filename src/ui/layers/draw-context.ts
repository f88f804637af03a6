import type { Point2, Pose2 } from '../../core/pose.js';
import type { Scene } from '../../scene/types.js';
import type { ViewTransform } from '../frames/view-transform.js';
import type { RunState } from '../run/run-state.js';
import type { Layer } from './registry.js';

/** Transient editor drawing (not a layer: always on while a tool uses it). */
export interface EditorOverlay {
  /** Vertices of the polyline being drawn, plus the snapped cursor. */
  polyline: Point2[];
  cursor: Point2 | null;
  /** Where the cursor snapped ('end' shows a ring). */
  snapKind: string;
  /** Measuring tool: the first point, and the second (or the cursor). */
  measure: Point2[];
  /** Rubber band selection box corners. */
  box: [Point2, Point2] | null;
  /** The start pose being placed (drag sets heading). */
  startPreview: Pose2 | null;
}

/** Everything a 2D layer needs to draw one frame. */
export interface DrawContext {
  ctx: CanvasRenderingContext2D;
  view: ViewTransform;
  scene: Scene;
  run: RunState;
  /** map frame → world (the scene's start pose; identity for logs, whose map frame is the world). */
  mapToWorld: Pose2;
  selection: ReadonlySet<number>;
  overlay: EditorOverlay;
  /** A log is replaying: there is no scene to edit (no start or goal to show). */
  replay: boolean;
}

export type Layer2D = Layer<DrawContext>;

/** Device pixels per CSS pixel of the canvas being drawn (its backing store over its layout size). */
export function canvasDpr(dc: DrawContext): number {
  return dc.ctx.canvas.width / Math.max(1, dc.view.width);
}

/** Sets the canvas transform so that drawing in world metres lands right; `frame` is map→world. */
export function setWorldTransform(dc: DrawContext, frame?: Pose2): void {
  dc.ctx.setTransform(...dc.view.canvasMatrix(canvasDpr(dc), frame));
}

/** Back to CSS-pixel drawing. */
export function setScreenTransform(dc: DrawContext): void {
  const dpr = canvasDpr(dc);
  dc.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
}

/** Line width of `px` screen pixels while in world transform. */
export function px(dc: DrawContext, n: number): number {
  return n / dc.view.scale;
}

export const COLORS = {
  wall: '#1f2a37',
  wallSelected: '#e8590c',
  truth: '#2f9e44',
  odom: '#f08c00',
  est: '#1971c2',
  path: '#c2255c',
  ray: 'rgba(224, 49, 49, 0.18)',
  point: '#e03131',
  lineMap: '#5f3dc4',
  goal: '#d6336c',
  start: '#0b7285',
  grid: 'rgba(0, 0, 0, 0.07)',
  gridMajor: 'rgba(0, 0, 0, 0.16)',
} as const;

/** Distinct colours for clusters (thesis figures 26–27 colour each cluster). */
export const CLUSTER_COLORS = ['#e03131', '#1971c2', '#2f9e44', '#f08c00', '#9c36b5', '#0c8599', '#e8590c', '#5c940d'];
