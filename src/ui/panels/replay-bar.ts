import type { ReplayBar } from '../shell/session.js';
import { byId, setText } from './dom.js';

/** What the replay bar's controls ask of the app. */
export interface ReplayActions {
  seek(index: number): void;
  /** Play the log back, or pause it when it plays. */
  toggleReplay(): void;
  closeReplay(): void;
}

/** The bar under the view while a log is open: name, progress, timeline, Replay, Close log. */
export class ReplayBarPanel {
  private readonly panel = byId('replay');
  private readonly name = byId('replay-name');
  private readonly progress = byId<HTMLProgressElement>('replay-progress');
  private readonly phase = byId('replay-phase');
  private readonly play = byId<HTMLButtonElement>('replay-play');
  private readonly timeline = byId<HTMLInputElement>('timeline');
  private readonly label = byId('timeline-label');

  constructor(actions: ReplayActions) {
    byId('replay-close').addEventListener('click', () => actions.closeReplay());
    this.play.addEventListener('click', () => actions.toggleReplay());
    this.timeline.addEventListener('input', () => actions.seek(Number(this.timeline.value)));
  }

  show(bar: Readonly<ReplayBar>): void {
    this.panel.hidden = !bar.open;
    if (bar.state) this.panel.dataset.state = bar.state;
    setText(this.name, bar.name);
    this.progress.value = bar.progress;
    if (bar.phase) this.progress.dataset.phase = bar.phase;
    setText(this.phase, bar.phaseText);
    // The range clamps its value to max: set max first.
    this.timeline.max = String(bar.max);
    this.timeline.value = String(bar.index);
    this.timeline.disabled = !bar.seekable;
    this.play.disabled = !bar.seekable;
    setText(this.play, bar.playing ? 'Pause replay' : 'Replay');
    setText(this.label, bar.label);
  }
}
