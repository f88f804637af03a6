import { describe, expect, it } from 'vitest';
import { getPreset } from '../../src/scene/presets.js';
import { SceneDoc } from '../../src/ui/editor/scene-doc.js';

const empty = () => ({ ...getPreset('seed-floor')!, walls: [] as [number, number, number, number][] });

describe('SceneDoc', () => {
  it('adds, deletes and undoes walls, one step each', () => {
    const d = new SceneDoc(empty());
    d.addWalls([
      [0, 0, 1, 0],
      [1, 0, 1, 1],
    ]);
    d.addWalls([[5, 5, 6, 5]]);
    expect(d.scene.walls).toHaveLength(3);
    d.select([0]);
    d.deleteSelection();
    expect(d.scene.walls).toEqual([
      [1, 0, 1, 1],
      [5, 5, 6, 5],
    ]);
    d.undo();
    expect(d.scene.walls).toHaveLength(3);
    d.undo();
    expect(d.scene.walls).toHaveLength(2);
    d.redo();
    d.redo();
    expect(d.scene.walls).toHaveLength(2);
  });

  it('drops zero-length walls (the double-click that ends a polyline)', () => {
    const d = new SceneDoc(empty());
    d.addWalls([
      [0, 0, 0, 0],
      [0, 0, 2, 0],
    ]);
    expect(d.scene.walls).toEqual([[0, 0, 2, 0]]);
    d.addWalls([[3, 3, 3, 3]]);
    expect(d.canUndo()).toBe(true);
    d.undo();
    expect(d.scene.walls).toEqual([]);
  });

  it('a drag is one undo step however many previews it takes', () => {
    const d = new SceneDoc(empty());
    d.addWalls([[0, 0, 1, 0]]);
    for (let i = 1; i <= 10; i++) d.previewMove([0], i * 0.1, 0);
    d.commitPreview();
    expect(d.scene.walls[0]![0]).toBeCloseTo(1, 9);
    d.undo();
    expect(d.scene.walls[0]).toEqual([0, 0, 1, 0]);
    d.undo();
    expect(d.scene.walls).toEqual([]);
  });

  it('edits never leak into earlier snapshots', () => {
    const d = new SceneDoc(empty());
    d.addWalls([[0, 0, 1, 0]]);
    const before = d.scene;
    d.previewMove([0], 1, 1);
    d.cancelPreview();
    expect(d.scene).toBe(before);
    expect(d.scene.walls[0]).toEqual([0, 0, 1, 0]);
    d.setGoal({ x: 3, y: 4 });
    d.setStart({ x: 1, y: 1, theta: 0.5 });
    d.undo();
    d.undo();
    expect(d.scene.goal).toEqual(before.goal);
    expect(d.scene.start).toEqual(before.start);
  });

  it('reports why it changed', () => {
    const d = new SceneDoc(empty());
    const why: string[] = [];
    d.onChange((w) => why.push(w));
    d.addWalls([[0, 0, 1, 0]]);
    d.select([0]);
    d.undo();
    d.redo();
    d.load(getPreset('maze')!);
    d.setSeed(7);
    d.setSeed(7);
    expect(why).toEqual(['edit', 'selection', 'undo', 'redo', 'load', 'edit']);
  });
});
