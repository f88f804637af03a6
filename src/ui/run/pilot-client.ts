import type { FromWorker, ToWorker } from './protocol.js';

/**
 * The main thread's handle on the Pilot worker. The worker runs the simulator (or the real
 * robot, or a log), SLAM and the planner; the page only draws what it sends.
 */
export class PilotClient {
  private readonly worker: Worker;
  private readonly listeners: ((m: FromWorker) => void)[] = [];

  constructor() {
    this.worker = new Worker(new URL('./pilot-worker.ts', import.meta.url), { type: 'module', name: 'rumbo-pilot' });
    this.worker.addEventListener('message', (e: MessageEvent<FromWorker>) => {
      for (const fn of this.listeners) fn(e.data);
    });
    this.worker.addEventListener('error', (e) => {
      e.preventDefault();
      const m: FromWorker = { type: 'error', message: `the simulation worker failed: ${e.message || 'unknown error'}` };
      for (const fn of this.listeners) fn(m);
    });
  }

  on(fn: (m: FromWorker) => void): void {
    this.listeners.push(fn);
  }

  send(m: ToWorker, transfer: Transferable[] = []): void {
    this.worker.postMessage(m, transfer);
  }
}
