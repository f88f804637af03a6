/**
 * Breadth-first search for the nearest cell (in steps, 8-connected) that satisfies a test,
 * moving only through cells that `through` allows, within a step budget. Used to step the
 * start off an inflated obstacle edge and to move a goal that lies in one.
 */
export function nearestCell(
  width: number,
  height: number,
  from: number,
  accept: (i: number) => boolean,
  through: (i: number) => boolean,
  maxSteps: number,
): number[] | null {
  const n = width * height;
  if (from < 0 || from >= n) return null;
  if (accept(from)) return [from];
  const parent = new Map<number, number>();
  parent.set(from, -1);
  let frontier = [from];
  for (let step = 0; step < maxSteps && frontier.length > 0; step++) {
    const next: number[] = [];
    for (const c of frontier) {
      const cx = c % width;
      const cy = (c - cx) / width;
      for (let dy = -1; dy <= 1; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          if (dx === 0 && dy === 0) continue;
          const nx = cx + dx;
          const ny = cy + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const ni = ny * width + nx;
          if (parent.has(ni)) continue;
          parent.set(ni, c);
          if (accept(ni)) {
            const path = [ni];
            for (let p = c; p !== -1; p = parent.get(p)!) path.push(p);
            return path.reverse();
          }
          if (through(ni)) next.push(ni);
        }
      }
    }
    frontier = next;
  }
  return null;
}
