import { describe, expect, it } from 'vitest';
import { metricRows } from '../../src/ui/panels/metrics-panel.js';
import { outcomeText } from '../../src/ui/panels/outcome-badge.js';
import { formatMetres, scaleBarLength } from '../../src/ui/layers/scale-bar.js';
import { gridStep } from '../../src/ui/layers/background-grid.js';
import { teleopCommand } from '../../src/ui/teleop-keys.js';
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
});
