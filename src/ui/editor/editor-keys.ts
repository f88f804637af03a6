/**
 * The editor's own keys as data, without the DOM: what a key press means to the tools
 * (editor/tools.ts carries it out). The keyboard panel hands a key here only when no focused
 * control takes it, it is no app shortcut (shell/keymap.ts) and it does not drive the robot.
 */
/** The editor's tools (tools.ts holds their labels and behaviour). */
export type ToolName = 'select' | 'wall' | 'start' | 'goal' | 'measure';

export type EditorKeyAction =
  /** Esc: drop the polyline, then the measurement, then the selection. */
  | { kind: 'cancel' }
  /** Enter: finish the polyline. */
  | { kind: 'finish' }
  | { kind: 'delete' }
  /** Arrows: move what the tool holds (start, goal, the selected walls), else pan; dx, dy in steps. */
  | { kind: 'arrow'; dx: -1 | 0 | 1; dy: -1 | 0 | 1; big: boolean; repeat: boolean }
  /** Q / E with the Start pose tool: turn the start counter-clockwise (+1) or clockwise (−1). */
  | { kind: 'turn'; dir: 1 | -1; big: boolean; repeat: boolean }
  /** [ and ]: select the previous or next wall. */
  | { kind: 'select-step'; dir: 1 | -1 };

export interface EditorKeyPress {
  key: string;
  ctrlKey: boolean;
  metaKey: boolean;
  altKey: boolean;
  shiftKey: boolean;
  repeat?: boolean;
}

/** A nudge is the snap step (1 cm with snap off); Shift makes it this many times larger. */
export const BIG_STEP_FACTOR = 10;
/** Nudge with snap off [m]. */
export const FINE_STEP_M = 0.01;
/** A turn of the start [rad]: 15°, Shift 90°. */
export const TURN_STEP_RAD = Math.PI / 12;
export const BIG_TURN_RAD = Math.PI / 2;
/** Panning by arrow key [CSS px]; Shift pans this many times further. */
export const PAN_STEP_PX = 40;

const ARROWS: Readonly<Record<string, [-1 | 0 | 1, -1 | 0 | 1]>> = Object.freeze({
  ArrowLeft: [-1, 0],
  ArrowRight: [1, 0],
  ArrowUp: [0, 1],
  ArrowDown: [0, -1],
});

/** What `e` means to the editor with `tool` active, or null. */
export function editorKeyAction(e: EditorKeyPress, tool: ToolName): EditorKeyAction | null {
  if (e.ctrlKey || e.metaKey || e.altKey) return null;
  const repeat = e.repeat === true;
  switch (e.key) {
    case 'Escape':
      return { kind: 'cancel' };
    case 'Enter':
      return { kind: 'finish' };
    case 'Delete':
    case 'Backspace':
      return { kind: 'delete' };
    case '[':
      return { kind: 'select-step', dir: -1 };
    case ']':
      return { kind: 'select-step', dir: 1 };
  }
  const arrow = ARROWS[e.key];
  if (arrow) return { kind: 'arrow', dx: arrow[0], dy: arrow[1], big: e.shiftKey, repeat };
  if (tool === 'start' && (e.key === 'q' || e.key === 'Q')) return { kind: 'turn', dir: 1, big: e.shiftKey, repeat };
  if (tool === 'start' && (e.key === 'e' || e.key === 'E')) return { kind: 'turn', dir: -1, big: e.shiftKey, repeat };
  return null;
}

/** The nudge step [m] for the snap step `gridM` (0 = off). */
export function nudgeStep(gridM: number, big: boolean): number {
  return (gridM > 0 ? gridM : FINE_STEP_M) * (big ? BIG_STEP_FACTOR : 1);
}

/** The wall `[` / `]` selects: after the highest selected (before the lowest), wrapping; the first or last when none is. */
export function steppedWall(count: number, selection: ReadonlySet<number>, dir: 1 | -1): number | null {
  if (count === 0) return null;
  if (selection.size === 0) return dir > 0 ? 0 : count - 1;
  const from = dir > 0 ? Math.max(...selection) : Math.min(...selection);
  return (((from + dir) % count) + count) % count;
}
