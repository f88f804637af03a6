/**
 * Every keyboard shortcut as the help dialog lists it, with who obeys it: the app's commands
 * (shell/keymap.ts), the editor's own keys (editor/editor-keys.ts), manual driving
 * (shell/teleop-keys.ts), or a modifier held with the pointer. A test keeps them in step.
 */
export type ShortcutScope = 'app' | 'editor' | 'drive' | 'modifier';

export const SHORTCUTS: { keys: string[]; what: string; by: ShortcutScope }[] = [
  { keys: ['Space'], what: 'Play / pause', by: 'app' },
  { keys: ['.'], what: 'Step one scan', by: 'app' },
  { keys: ['R'], what: 'Reset the run', by: 'app' },
  { keys: ['1', '2', '3', '4'], what: 'Speed 1×, 4×, 16×, as fast as possible', by: 'app' },
  { keys: ['W', 'A', 'S', 'D'], what: 'Drive by hand while a run is on (arrow keys too)', by: 'drive' },
  { keys: ['V'], what: 'Select tool', by: 'app' },
  { keys: ['L'], what: 'Draw walls tool', by: 'app' },
  { keys: ['P'], what: 'Start pose tool', by: 'app' },
  { keys: ['G'], what: 'Goal tool', by: 'app' },
  { keys: ['M'], what: 'Measure tool', by: 'app' },
  { keys: ['T'], what: 'Type a wall by its coordinates [m]', by: 'app' },
  { keys: ['←', '→', '↑', '↓'], what: 'Move the selected walls, or the start / goal with its tool, by the snap step (Shift: 10×); with nothing to move, pan', by: 'editor' },
  { keys: ['Q', 'E'], what: 'Start pose tool: turn the start left / right by 15° (Shift: 90°)', by: 'editor' },
  { keys: ['[', ']'], what: 'Select the previous / next wall', by: 'editor' },
  { keys: ['Ctrl+A'], what: 'Select every wall', by: 'app' },
  { keys: ['Shift'], what: 'While drawing: align with the x or y axis', by: 'modifier' },
  { keys: ['Enter'], what: 'Finish the polyline', by: 'editor' },
  { keys: ['Esc'], what: 'Cancel the polyline, measurement or selection; close a dialog or the Export menu', by: 'editor' },
  { keys: ['Delete'], what: 'Delete the selected walls', by: 'editor' },
  { keys: ['Ctrl+Z'], what: 'Undo', by: 'app' },
  { keys: ['Ctrl+Shift+Z', 'Ctrl+Y'], what: 'Redo', by: 'app' },
  { keys: ['+', '=', '-'], what: 'Zoom in (+ or =) / out (-)', by: 'app' },
  { keys: ['F'], what: 'Fit the scene in the view', by: 'app' },
  { keys: ['?'], what: 'This help', by: 'app' },
];

/** The KeyboardEvent.key of a key as the help shows it ('Space' → ' ', '←' → 'ArrowLeft'). */
export function eventKey(shown: string): string {
  const named: Record<string, string> = { Space: ' ', Esc: 'Escape', '←': 'ArrowLeft', '→': 'ArrowRight', '↑': 'ArrowUp', '↓': 'ArrowDown' };
  return named[shown] ?? shown;
}

export function fillShortcutTable(table: HTMLTableElement): void {
  // The caption (index.html) names the table for screen readers; the rows are ours.
  table.replaceChildren(...(table.caption ? [table.caption] : []));
  for (const s of SHORTCUTS) {
    const tr = table.insertRow();
    const k = tr.insertCell();
    s.keys.forEach((key, i) => {
      if (i > 0) k.append(' ');
      const kbd = document.createElement('kbd');
      kbd.textContent = key;
      k.append(kbd);
    });
    tr.insertCell().textContent = s.what;
  }
}
