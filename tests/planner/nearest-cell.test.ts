import { describe, expect, it } from 'vitest';
import { nearestCell } from '../../src/planner/nearest-cell.js';

/** A grid from rows of text ('#' blocked, '*' accepted, 'S' start, '.' free), row 0 first. */
function grid(rows: string[]) {
  const width = rows[0]!.length;
  const height = rows.length;
  const cells = rows.join('');
  return {
    width,
    height,
    start: cells.indexOf('S'),
    accept: (i: number) => cells[i] === '*',
    through: (i: number) => cells[i] !== '#',
    xy: (i: number) => [i % width, Math.floor(i / width)] as const,
  };
}

/** Every step of the path is one of the 8 neighbours of the one before. */
function eightConnected(path: number[], width: number): boolean {
  return path.every((c, k) => {
    if (k === 0) return true;
    const p = path[k - 1]!;
    const dx = Math.abs((c % width) - (p % width));
    const dy = Math.abs(Math.floor(c / width) - Math.floor(p / width));
    return Math.max(dx, dy) === 1;
  });
}

describe('nearestCell', () => {
  it('has no answer for a start outside the grid, and answers the start itself when it is accepted', () => {
    const g = grid(['S.*']);
    expect(nearestCell(3, 1, -1, () => true, () => true, 10)).toBeNull();
    expect(nearestCell(3, 1, 3, () => true, () => true, 10)).toBeNull();
    expect(nearestCell(3, 1, 0, () => true, () => true, 10)).toEqual([0]);
    expect(nearestCell(3, 1, 2, () => true, () => true, 10)).toEqual([2]);
    expect(nearestCell(g.width, g.height, g.start, g.accept, g.through, 10)).toEqual([0, 1, 2]);
  });

  it('finds an accepted cell in each of the 8 directions in one step, the path running from the start', () => {
    for (const [dx, dy] of [[-1, -1], [0, -1], [1, -1], [-1, 0], [1, 0], [-1, 1], [0, 1], [1, 1]] as const) {
      const rows = ['...', '.S.', '...'].map((r, y) => [...r].map((ch, x) => (x === 1 + dx && y === 1 + dy ? '*' : ch)).join(''));
      const g = grid(rows);
      const path = nearestCell(g.width, g.height, g.start, g.accept, g.through, 1);
      expect(path, `direction ${dx},${dy}`).toEqual([4, (1 + dy) * 3 + 1 + dx]);
    }
  });

  it('counts steps 8-connected: the diagonal one three steps away beats the straight one four away', () => {
    const g = grid([
      '.........',
      '.........',
      '.........',
      '...S....*',
      '.........',
      '.........',
      '......*..',
    ]);
    const path = nearestCell(g.width, g.height, g.start, g.accept, g.through, 10)!;
    expect(g.xy(path[path.length - 1]!)).toEqual([6, 6]);
    expect(path).toHaveLength(4);
    expect(path[0]).toBe(g.start);
    expect(eightConnected(path, g.width)).toBe(true);
  });

  it('does not wrap round a row end: the cell after the last of a row is far', () => {
    // Start at the end of row 0; the accepted cell starts row 1 (the next index) but lies 4 columns away.
    const g = grid(['....S', '*....']);
    expect(nearestCell(g.width, g.height, g.start, g.accept, g.through, 3)).toBeNull();
    const path = nearestCell(g.width, g.height, g.start, g.accept, g.through, 4)!;
    expect(path).toHaveLength(5);
    expect(eightConnected(path, g.width)).toBe(true);
    // Nor back round a row start: the cell before the first of a row ends the row above.
    const left = grid(['....*', 'S....']);
    expect(nearestCell(left.width, left.height, left.start, left.accept, left.through, 3)).toBeNull();
    expect(nearestCell(left.width, left.height, left.start, left.accept, left.through, 4)).toHaveLength(5);
    // Nor off the top or bottom: a 1-row grid has no neighbours above or below.
    const line = grid(['*...S']);
    expect(nearestCell(line.width, line.height, line.start, line.accept, line.through, 3)).toBeNull();
    expect(nearestCell(line.width, line.height, line.start, line.accept, line.through, 4)).toEqual([4, 3, 2, 1, 0]);
  });

  it('moves only through cells it may pass, but may end on one it may not', () => {
    const walled = grid([
      '.....',
      '.###.',
      '.#S#*',
      '.###.',
      '.....',
    ]);
    expect(nearestCell(walled.width, walled.height, walled.start, walled.accept, walled.through, 1_000)).toBeNull();
    // The accepted cell is itself blocked: reaching it is allowed, passing it is not.
    const g = grid(['S.#*']);
    const blockedTarget = (i: number) => i === 2;
    expect(nearestCell(g.width, g.height, g.start, blockedTarget, g.through, 5)).toEqual([0, 1, 2]);
    expect(nearestCell(g.width, g.height, g.start, g.accept, g.through, 5)).toBeNull();
  });

  it('stops within its step budget, and stops early once nothing is left to search', () => {
    const g = grid(['S....*']);
    expect(nearestCell(g.width, g.height, g.start, g.accept, g.through, 4)).toBeNull();
    expect(nearestCell(g.width, g.height, g.start, g.accept, g.through, 5)).toHaveLength(6);
    // Enclosed: the frontier empties after one step; a budget of 2^53 steps must not be walked.
    const boxed = grid(['###', '#S#', '###', '..*']);
    expect(nearestCell(boxed.width, boxed.height, boxed.start, boxed.accept, boxed.through, Number.MAX_SAFE_INTEGER)).toBeNull();
  });
});
