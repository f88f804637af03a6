import type { Point2 } from '../../core/pose.js';
import { byId, setText } from './dom.js';

/** The status line: what the tool does, the cursor [m], the wall count, the last measurement, the frame rate. */
export class StatusBar {
  private readonly hint = byId('status-hint');
  private readonly cursor = byId('status-cursor');
  private readonly walls = byId('status-walls');
  private readonly measure = byId('status-measure');
  private readonly fps = byId('status-fps');

  showHint(text: string): void {
    setText(this.hint, text);
  }

  showCursor(p: Point2): void {
    setText(this.cursor, `x ${p.x.toFixed(2)} m, y ${p.y.toFixed(2)} m`);
  }

  showWalls(n: number): void {
    setText(this.walls, `${n} wall${n === 1 ? '' : 's'}`);
  }

  showMeasured(metres: number): void {
    setText(this.measure, `Measured: ${metres.toFixed(3)} m`);
  }

  showFps(fps: number): void {
    setText(this.fps, `${fps.toFixed(0)} fps`);
  }
}
