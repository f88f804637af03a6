import type { ViewTransform } from './frames/view-transform.js';
import type { DrawContext } from './layers/draw-context.js';
import type { LayerRegistry } from './layers/registry.js';
import { drawOverlay } from './editor/overlay-draw.js';

/** The frame rate is counted over this window [ms]: long enough to read steadily. */
const FPS_WINDOW_MS = 1000;

/**
 * The 2D canvas: sizes its backing store to the element (device pixels), draws the visible
 * layers when something changed, once per animation frame at most, and measures the page's
 * frame rate (animation frames per second, whether or not anything was drawn).
 */
export class CanvasView {
  private dirty = true;
  private frames = 0;
  private fpsT0 = performance.now();
  fps = 0;
  private readonly listeners: (() => void)[] = [];

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly view: ViewTransform,
    private readonly layers: LayerRegistry<DrawContext>,
    private readonly context: () => DrawContext,
  ) {
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
    layers.onChange(() => this.requestDraw());
    const loop = (): void => {
      this.tick();
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  /** Called every animation frame (the app's per-frame work hangs here). */
  onFrame(fn: () => void): void {
    this.listeners.push(fn);
  }

  requestDraw(): void {
    this.dirty = true;
  }

  private resize(): void {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, this.canvas.clientWidth);
    const h = Math.max(1, this.canvas.clientHeight);
    this.view.width = w;
    this.view.height = h;
    this.canvas.width = Math.round(w * dpr);
    this.canvas.height = Math.round(h * dpr);
    this.dirty = true;
  }

  private tick(): void {
    this.frames++;
    const now = performance.now();
    if (now - this.fpsT0 >= FPS_WINDOW_MS) {
      this.fps = (this.frames * 1000) / (now - this.fpsT0);
      this.frames = 0;
      this.fpsT0 = now;
    }
    for (const fn of this.listeners) fn();
    if (this.dirty) {
      this.dirty = false;
      this.draw();
    }
  }

  draw(): void {
    const dc = this.context();
    const { ctx } = dc;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    for (const l of this.layers.visible()) {
      ctx.save();
      l.draw(dc);
      ctx.restore();
    }
    ctx.save();
    drawOverlay(dc);
    ctx.restore();
  }
}
