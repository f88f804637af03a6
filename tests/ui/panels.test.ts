import { describe, expect, it } from 'vitest';
import { metricRows } from '../../src/ui/panels/metrics-panel.js';
import { outcomeText } from '../../src/ui/panels/outcome-badge.js';
import { formatMetres, scaleBarLength } from '../../src/ui/layers/scale-bar.js';
import { gridStep } from '../../src/ui/layers/background-grid.js';
import { HeldKeys, teleopCommand } from '../../src/ui/shell/teleop-keys.js';
import { parseSeed } from '../../src/ui/panels/run-panel.js';
import { dropAction, fileKind } from '../../src/ui/panels/files-panel.js';
import { exporters } from '../../src/ui/share/exporters.js';
import { RunState } from '../../src/ui/run/run-state.js';
import { FrameBuilder } from '../../src/ui/run/frame-builder.js';
import { gridToRgba, rosMapGrey } from '../../src/ui/layers/occupancy-grid.js';

describe('panels and view helpers', () => {
  it('formats the metrics a user reads', () => {
    const rows = Object.fromEntries(
      metricRows({ time: 12.34, scans: 62, poseErrorM: 0.0213, ateM: 0.0301, collisions: 0, slamMs: 1.234, slamMeanMs: 2, pathLengthM: 3.5, distanceToGoalM: 0.8 }, 59.6),
    );
    expect(rows['Time']).toBe('12.3 s');
    expect(rows['Pose error now']).toBe('0.021 m');
    expect(rows['ATE (RMSE)']).toBe('0.030 m');
    expect(rows['SLAM time / scan']).toBe('1.23 ms (mean 2.00)');
    expect(rows['Frame rate']).toBe('60 fps');
    expect(rows['Planner says']).toBe('—');
    const said = Object.fromEntries(metricRows({ time: 1, scans: 5, collisions: 0, slamMs: 1, slamMeanMs: 1, pathLengthM: 0, note: 'following the path to the goal through the door of room 3, then on' }, 60));
    expect(said['Planner says']).toHaveLength(48);
    expect(said['Planner says']!.endsWith('…')).toBe(true);
    const warned = Object.fromEntries(metricRows({ time: 1, scans: 5, collisions: 0, slamMs: 1, slamMeanMs: 1, pathLengthM: 0, note: 'x', warning: 'odometry jump detected' }, 60));
    expect(warned['Planner says']).toBe('SLAM: odometry jump detected');
    expect(Object.fromEntries(metricRows(null, 0))['Pose error now']).toBe('—');
  });

  it('says the outcome plainly, with the reason', () => {
    expect(outcomeText({ kind: 'reached' }, false, true)).toEqual({ kind: 'reached', text: 'Goal reached' });
    expect(outcomeText({ kind: 'unreachable', reason: 'goal enclosed' }, false, true).text).toBe('Unreachable: goal enclosed');
    expect(outcomeText({ kind: 'collision', reason: 'at (1, 2)' }, false, true).text).toBe('Collision: at (1, 2)');
    expect(outcomeText({ kind: 'running' }, true, true).text).toBe('Running');
    expect(outcomeText({ kind: 'running' }, false, false).text).toBe('Ready');
  });

  it('scale bar and grid steps stay 1-2-5 and fit', () => {
    expect(scaleBarLength(100)).toBe(1);
    expect(scaleBarLength(30)).toBe(5);
    expect(scaleBarLength(1000)).toBe(0.1);
    expect(formatMetres(0.5)).toBe('50 cm');
    expect(formatMetres(2)).toBe('2 m');
    expect(gridStep(60)).toBe(0.2);
    expect(gridStep(300)).toBe(0.05);
  });

  it('teleop keys give forward, turning and reverse wheel speeds within limits', () => {
    expect(teleopCommand(new Set(['w']), 0.3)).toEqual({ left: 0.3, right: 0.3 });
    const left = teleopCommand(new Set(['a']), 0.3);
    expect(left.right).toBeGreaterThan(0);
    expect(left.left).toBeLessThan(0);
    const arc = teleopCommand(new Set(['ArrowUp', 'ArrowRight']), 0.3);
    expect(arc.left).toBeGreaterThan(arc.right);
    expect(Math.max(Math.abs(arc.left), Math.abs(arc.right))).toBeLessThanOrEqual(0.3);
    expect(teleopCommand(new Set(['s']), 0.3)).toEqual({ left: -0.3, right: -0.3 });
  });

  it('draws the grid in the ROS map palette with north up', () => {
    expect(rosMapGrey(-1)).toBe(205);
    expect(rosMapGrey(0)).toBe(254);
    expect(rosMapGrey(100)).toBe(0);
    // 2×2 grid: row 0 (bottom) = [free, occupied], row 1 (top) = [unknown, free].
    const rgba = gridToRgba({ resolution: 0.05, originX: 0, originY: 0, width: 2, height: 2, data: Int8Array.from([0, 100, -1, 0]) });
    expect([rgba[0], rgba[4], rgba[8], rgba[12]]).toEqual([205, 254, 254, 0]);
  });

  it('held driving keys: one command per change, none for key repeat, stop when the page loses focus', () => {
    const keys = new HeldKeys();
    expect(keys.press('w', 0.3)).toEqual({ left: 0.3, right: 0.3 });
    expect(keys.press('w', 0.3)).toBeUndefined();
    const arc = keys.press('a', 0.3)!;
    expect(arc.right).toBeGreaterThan(arc.left);
    expect(keys.release('a', 0.3)).toEqual({ left: 0.3, right: 0.3 });
    expect(keys.release('q', 0.3)).toBeUndefined();
    expect(keys.release('w', 0.3)).toBeNull();
    keys.press('ArrowDown', 0.3);
    expect(keys.releaseAll()).toBe(true);
    expect(keys.releaseAll()).toBe(false);
    expect(keys.release('ArrowDown', 0.3)).toBeUndefined();
  });

  it('a typed seed is a whole number in the RNG\'s range, or a message saying so', () => {
    expect(parseSeed('42')).toEqual({ ok: true, seed: 42 });
    expect(parseSeed('4294967295')).toEqual({ ok: true, seed: 4294967295 });
    for (const bad of ['-1', '1.5', '4294967296', 'abc']) {
      const r = parseSeed(bad);
      expect(r.ok, bad).toBe(false);
      expect(!r.ok && r.message).toBe(`Seed must be a whole number from 0 to 4294967295, not '${bad}'`);
    }
  });

  it('a dropped file is a scene by its .json name, part of a ROS map by .yaml/.yml/.pgm, else a log', () => {
    expect(fileKind('room.JSON')).toBe('scene');
    expect(fileKind('aces.log.gz')).toBe('log');
    expect(fileKind('intel.clf')).toBe('log');
    expect(['map.yaml', 'lab.YML', 'map (1).pgm'].map(fileKind)).toEqual(['map', 'map', 'map']);
  });

  it('a drop loads one scene or one log, or a map from its files together; anything else says what to drop', () => {
    expect(dropAction([])).toEqual({ kind: 'none' });
    expect(dropAction(['box.json'])).toEqual({ kind: 'scene', index: 0 });
    expect(dropAction(['aces.log.gz'])).toEqual({ kind: 'log', index: 0 });
    expect(dropAction(['map.pgm', 'map.yaml'])).toEqual({ kind: 'map' });
    // A lone part of a map goes to the map import, which says what is missing.
    expect(dropAction(['map.yaml'])).toEqual({ kind: 'map' });
    expect(dropAction(['a.json', 'b.log'])).toEqual({ kind: 'error', message: "Drop one scene or one log, or a map's .yaml and .pgm together (got 2 files: a.json, b.log)" });
    expect(dropAction(['map.yaml', 'map.pgm', 'notes.txt']).kind).toBe('error');
  });

  it('the Export menu says why before there is a map or a trajectory, and names its files after', async () => {
    const run = new RunState();
    let asked = 0;
    const menu = exporters({
      run,
      mapToWorld: () => ({ x: 0, y: 0, theta: 0 }),
      viewPng: async () => null,
      mcap: async () => (asked++, { ok: false, message: 'Nothing recorded yet: run the robot or replay a log first' }),
    });
    expect(menu.map((x) => x.label)).toEqual([
      'Export map (YAML + PGM)',
      'Export map (PNG)',
      'Export view (PNG)',
      'Export trajectory (TSV)',
      'Export trajectory (TUM, for evo)',
      'Export session (MCAP, for Foxglove)',
    ]);
    const byId = (id: string) => menu.find((x) => x.id === id)!;
    expect(await byId('export-map').files()).toBe('No map yet: run the robot or replay a log first');
    expect(await byId('export-png').files()).toBe('No map yet: run the robot or replay a log first');
    expect(await byId('export-traj').files()).toBe('No trajectory yet: run the robot or replay a log first');
    expect(await byId('export-tum').files()).toBe('No trajectory yet: run the robot or replay a log first');
    expect(await byId('export-mcap').files()).toBe('Nothing recorded yet: run the robot or replay a log first');
    expect(asked).toBe(1);
    expect(await byId('export-view').files()).toEqual([]);
    const fb = new FrameBuilder();
    fb.add({ time: 0, stamp: 0, est: { x: 0, y: 0, theta: 0 }, odom: { x: 0, y: 0, theta: 0 } });
    const base = { mode: 'sim' as const, running: false, estPose: { x: 0, y: 0, theta: 0 }, odomPose: { x: 0, y: 0, theta: 0 } };
    run.apply(fb.build(base, null, { time: 0, scans: 1, collisions: 0, slamMs: 0, slamMeanMs: 0, pathLengthM: 0 }, { kind: 'running' }, true).msg);
    run.grid = { resolution: 0.05, originX: 0, originY: 0, width: 2, height: 1, data: Int8Array.from([0, 100]) };
    const map = (await byId('export-map').files()) as { name: string; type: string }[];
    expect(map.map((f) => [f.name, f.type])).toEqual([['map.yaml', 'text/yaml'], ['map.pgm', 'image/x-portable-graymap']]);
    const traj = (await byId('export-traj').files()) as { name: string; data: string }[];
    expect(traj[0]!.name).toBe('trajectory.tsv');
    expect(traj[0]!.data.split('\n')[1]!.startsWith('0\t')).toBe(true);
    // No truth in this run: one TUM file, the estimate.
    const tum = (await byId('export-tum').files()) as { name: string }[];
    expect(tum.map((f) => f.name)).toEqual(['trajectory.tum']);
  });

  it('the MCAP export saves the worker\'s file and says what it holds, and when the cap cut it short', async () => {
    const data = new ArrayBuffer(2_500_000);
    const ok = { ok: true as const, name: 'office-seed1.mcap', data, scans: 283, maps: 57, seconds: 56.6, capped: false, capBytes: 64_000_000 };
    for (const capped of [false, true]) {
      const menu = exporters({ run: new RunState(), mapToWorld: () => ({ x: 0, y: 0, theta: 0 }), viewPng: async () => null, mcap: async () => ({ ...ok, capped }) });
      const r = (await menu.find((x) => x.id === 'export-mcap')!.files()) as { files: { name: string; data: unknown }[]; note: string; level: string };
      expect(r.files.map((f) => [f.name, f.data])).toEqual([['office-seed1.mcap', data]]);
      expect(r.note.startsWith('Saved office-seed1.mcap: 283 scans over 56.6 s, 57 maps, 2.5 MB')).toBe(true);
      expect(r.level).toBe(capped ? 'warn' : 'info');
      expect(r.note.includes('reached its 64 MB cap')).toBe(capped);
    }
  });
});
