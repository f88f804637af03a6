import type { Metrics } from '../run/protocol.js';

function fmt(v: number | undefined, digits: number, unit: string): string {
  return v === undefined || !Number.isFinite(v) ? '—' : `${v.toFixed(digits)} ${unit}`;
}

/** Rows of the metrics panel: label and formatted value (pure, so it is unit-tested). */
export function metricRows(m: Metrics | null, fps: number): [string, string][] {
  return [
    ['Time', m ? fmt(m.time, 1, 's') : '—'],
    ['Scans', m ? String(m.scans) : '—'],
    ['Pose error now', fmt(m?.poseErrorM, 3, 'm')],
    ['ATE (RMSE)', fmt(m?.ateM, 3, 'm')],
    ['Collisions', m ? String(m.collisions) : '—'],
    ['SLAM time / scan', m ? `${m.slamMs.toFixed(2)} ms (mean ${m.slamMeanMs.toFixed(2)})` : '—'],
    ['Path length', fmt(m?.pathLengthM, 2, 'm')],
    ['To goal', fmt(m?.distanceToGoalM, 2, 'm')],
    ['Frame rate', `${fps.toFixed(0)} fps`],
    // The planner's own words on what it is doing (or the SLAM's warning), cut to fit.
    ['Planner says', m?.warning ? `SLAM: ${m.warning}` : m?.note ? (m.note.length > 48 ? `${m.note.slice(0, 47)}…` : m.note) : '—'],
  ];
}

export class MetricsPanel {
  private cells = new Map<string, HTMLElement>();

  constructor(private readonly dl: HTMLElement) {
    for (const [label] of metricRows(null, 0)) {
      const dt = document.createElement('dt');
      dt.textContent = label;
      const dd = document.createElement('dd');
      dd.dataset.metric = label;
      dd.setAttribute('aria-label', label);
      dl.append(dt, dd);
      this.cells.set(label, dd);
    }
  }

  update(m: Metrics | null, fps: number): void {
    for (const [label, value] of metricRows(m, fps)) {
      const c = this.cells.get(label)!;
      if (c.textContent !== value) c.textContent = value;
    }
  }
}
