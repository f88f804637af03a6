import type { Outcome } from '../run/protocol.js';

/** The outcome as the user reads it. */
export function outcomeText(o: Outcome, running: boolean, started: boolean): { kind: string; text: string } {
  switch (o.kind) {
    case 'reached':
      return { kind: 'reached', text: 'Goal reached' };
    case 'collision':
      return { kind: 'collision', text: `Collision${o.reason ? `: ${o.reason}` : ''}` };
    case 'unreachable':
      return { kind: 'unreachable', text: `Unreachable: ${o.reason ?? 'no path to the goal'}` };
    case 'timeout':
      return { kind: 'timeout', text: `Timed out${o.reason ? `: ${o.reason}` : ''}` };
    case 'disconnected':
      return { kind: 'disconnected', text: `Robot disconnected${o.reason ? `: ${o.reason}` : ''}` };
    case 'stopped':
      return { kind: 'idle', text: o.reason ?? 'Stopped' };
    case 'running':
      return running ? { kind: 'running', text: 'Running' } : started ? { kind: 'idle', text: 'Paused' } : { kind: 'idle', text: 'Ready' };
  }
}

/** The badge while a log replays: its name, "running" while it plays back. */
export function replayText(name: string, playing: boolean): { kind: string; text: string } {
  return { kind: playing ? 'running' : 'idle', text: `Log replay: ${name}` };
}

/** The badge at the top right of the view. */
export class OutcomeBadge {
  constructor(private readonly el: HTMLElement) {}

  show(o: { kind: string; text: string }): void {
    if (this.el.textContent !== o.text) {
      this.el.textContent = o.text;
      this.el.title = o.text;
    }
    this.el.dataset.kind = o.kind;
  }
}
