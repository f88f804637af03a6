import { describe, expect, it } from 'vitest';
import { getPreset } from '../../src/scene/presets.js';
import { SceneDoc } from '../../src/ui/editor/scene-doc.js';
import { parseTypedWall } from '../../src/ui/editor/typed-wall.js';

const fields = (x1: string, y1: string, x2: string, y2: string) => ({ x1, y1, x2, y2 });

describe('a wall typed by its coordinates', () => {
  it('reads metres with a dot or a comma, and names the field at fault', () => {
    expect(parseTypedWall(fields('0', '0', '4', '0'))).toEqual({ ok: true, wall: [0, 0, 4, 0] });
    expect(parseTypedWall(fields(' -1.5 ', '2,25', '+3', '.5'))).toEqual({ ok: true, wall: [-1.5, 2.25, 3, 0.5] });
    expect(parseTypedWall(fields('1e1', '0', '0', '0'))).toEqual({ ok: true, wall: [10, 0, 0, 0] });
    expect(parseTypedWall(fields('0', '', '1', '1'))).toEqual({ ok: false, field: 'y1', message: 'y1 is empty: type a number of metres' });
    expect(parseTypedWall(fields('0', '0', '3 m', '1'))).toEqual({ ok: false, field: 'x2', message: "x2: '3 m' is not a number of metres" });
    expect(parseTypedWall(fields('0', '0', '1', '1,2,3'))).toEqual({ ok: false, field: 'y2', message: "y2: '1,2,3' is not a number of metres" });
    expect(parseTypedWall(fields('0', '0', 'NaN', '1')).ok).toBe(false);
    expect(parseTypedWall(fields('0', '0', 'Infinity', '1')).ok).toBe(false);
    expect(parseTypedWall(fields('0', '5000', '1', '1'))).toEqual({ ok: false, field: 'y1', message: 'y1: 5000 m is too far out (within ±1000 m)' });
    expect(parseTypedWall(fields('1', '1', '1.005', '1'))).toEqual({ ok: false, field: 'x2', message: 'The wall is 0.005 m long: its ends must be at least 0.01 m apart' });
  });
});

describe('keyboard moves in the scene document', () => {
  const doc = () => new SceneDoc(getPreset('seed-floor')!);

  it('a press of an arrow is one undo step; a held arrow (its repeats) is one step however long', () => {
    const d = doc();
    const w0 = [...d.scene.walls[0]!];
    d.moveWalls([0], 0.1, 0);
    d.moveWalls([0], 0.1, 0);
    expect(d.scene.walls[0]![0]).toBeCloseTo(w0[0]! + 0.2, 12);
    d.undo();
    expect(d.scene.walls[0]![0]).toBeCloseTo(w0[0]! + 0.1, 12);
    d.undo();
    expect(d.scene.walls[0]).toEqual(w0);
    // Held: the first press, then its repeats.
    d.moveWalls([0, 2], 0, -0.1);
    for (let i = 0; i < 9; i++) d.moveWalls([0, 2], 0, -0.1, true);
    expect(d.scene.walls[0]![1]).toBeCloseTo(w0[1]! - 1, 9);
    d.undo();
    expect(d.scene.walls[0]).toEqual(w0);
    expect(d.canUndo()).toBe(false);
  });

  it('a held key does not fold into a different move, nor into an edit after an undo', () => {
    const d = doc();
    const start = { ...d.scene.start };
    d.moveStart(0.1, 0, 0);
    d.moveGoal(0, 0.1, true);
    d.undo();
    expect(d.scene.start.x).toBeCloseTo(start.x + 0.1, 12);
    d.undo();
    expect(d.scene.start).toEqual(start);
    d.moveStart(0, 0, Math.PI / 2);
    d.undo();
    d.moveStart(0, 0, Math.PI / 2, true);
    d.undo();
    expect(d.scene.start).toEqual(start);
    // Turning wraps the heading to (−π, π].
    d.moveStart(0, 0, 3 * Math.PI);
    expect(Math.abs(d.scene.start.theta - Math.atan2(Math.sin(start.theta + 3 * Math.PI), Math.cos(start.theta + 3 * Math.PI)))).toBeLessThan(1e-12);
  });
});
