/**
 * A macrotask yield that is not clamped like nested setTimeout(0): long loops in the worker
 * (the Pilot at "as fast as possible", log replay) call it so messages from the page get in.
 */
const channel = new MessageChannel();
const waiting: (() => void)[] = [];
channel.port1.onmessage = () => waiting.shift()?.();

export function yieldTask(): Promise<void> {
  return new Promise((r) => {
    waiting.push(r);
    channel.port2.postMessage(0);
  });
}
