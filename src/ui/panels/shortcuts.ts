/** Every keyboard shortcut as the help dialog lists it (shell/keymap.ts obeys them; a test keeps the two in step). */
export const SHORTCUTS: { keys: string[]; what: string }[] = [
  { keys: ['Space'], what: 'Play / pause' },
  { keys: ['.'], what: 'Step one scan' },
  { keys: ['R'], what: 'Reset the run' },
  { keys: ['1', '2', '3', '4'], what: 'Speed 1×, 4×, 16×, as fast as possible' },
  { keys: ['W', 'A', 'S', 'D'], what: 'Drive by hand while a run is on (arrow keys too)' },
  { keys: ['V'], what: 'Select tool' },
  { keys: ['L'], what: 'Draw walls tool' },
  { keys: ['P'], what: 'Start pose tool' },
  { keys: ['G'], what: 'Goal tool' },
  { keys: ['M'], what: 'Measure tool' },
  { keys: ['Shift'], what: 'While drawing: align with the x or y axis' },
  { keys: ['Enter'], what: 'Finish the polyline' },
  { keys: ['Esc'], what: 'Cancel the polyline, measurement or selection' },
  { keys: ['Delete'], what: 'Delete the selected walls' },
  { keys: ['Ctrl+Z'], what: 'Undo' },
  { keys: ['Ctrl+Shift+Z', 'Ctrl+Y'], what: 'Redo' },
  { keys: ['F'], what: 'Fit the scene in the view' },
  { keys: ['?'], what: 'This help' },
];

export function fillShortcutTable(table: HTMLTableElement): void {
  table.replaceChildren();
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
