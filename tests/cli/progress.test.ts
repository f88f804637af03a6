import { describe, expect, it } from 'vitest';
import { Progress } from '../../src/cli/progress.js';

function stream(isTTY: boolean) {
  const out: string[] = [];
  return { out, s: { isTTY, columns: 100, write: (x: string) => out.push(x) } };
}

describe('progress line', () => {
  it('on a terminal: one line redrawn in place with percentage, rate and time left', () => {
    let t = 0;
    const { out, s } = stream(true);
    const p = new Progress({ label: 'slam grid', unit: 'bytes', total: 10e6, stream: s, now: () => t });
    t = 50;
    p.update(1e6); // within 100 ms of the start: not drawn
    expect(out).toHaveLength(0);
    t = 1000;
    p.update(2e6, '120 scans');
    t = 1050;
    p.update(2.1e6); // throttled
    t = 2000;
    p.update(4e6, '240 scans');
    expect(out).toHaveLength(2);
    for (const line of out) {
      expect(line.startsWith('\r')).toBe(true);
      expect(line.endsWith('\x1b[K')).toBe(true);
      expect(line).not.toContain('\n');
    }
    // 4 MB in 2 s: 2 MB/s, 6 MB to go: 3 s left.
    expect(out[1]).toBe('\rslam grid:  40%, 4.0/10.0 MB, 2.00 MB/s, 00:03 left, 240 scans\x1b[K');
    p.finish('slam grid: done');
    expect(out.slice(2)).toEqual(['\r\x1b[K', 'slam grid: done\n']);
  });

  it('not on a terminal: plain lines every few seconds; quiet: nothing', () => {
    let t = 0;
    const { out, s } = stream(false);
    const p = new Progress({ label: 'rumbo sim', unit: 's simulated', total: 600, stream: s, now: () => t, rate: (x) => `${x.toFixed(1)}× real time` });
    for (t = 0; t <= 12_000; t += 100) p.update(t / 10);
    expect(out).toHaveLength(2); // at 5 s and 10 s
    expect(out[0]).toBe('rumbo sim:  83%, 500/600 s simulated, 100.0× real time, 00:01 left\n');
    p.finish();
    expect(out).toHaveLength(2);
    const q = stream(true);
    const quiet = new Progress({ label: 'x', unit: 'scans', quiet: true, stream: q.s, now: () => t });
    t += 10_000;
    quiet.update(5);
    quiet.finish('summary');
    expect(q.out).toEqual([]);
  });

  it('without a total: count, rate and time elapsed', () => {
    let t = 0;
    const { out, s } = stream(true);
    const p = new Progress({ label: 'x', unit: 'scans', stream: s, now: () => t });
    t = 65_000;
    p.update(650);
    expect(out[0]).toBe('\rx: 650 scans, 10 scans/s, 01:05 elapsed\x1b[K');
    // A terminal that reports no width gets 80 columns, a narrow one a cut line.
    const noWidth = { out: [] as string[] };
    const q = new Progress({ label: 'x', unit: 'scans', stream: { isTTY: true, columns: 0, write: (x: string) => noWidth.out.push(x) }, now: () => t });
    t += 1000;
    q.update(650);
    expect(noWidth.out[0]!.endsWith('elapsed\x1b[K')).toBe(true);
    const narrow: string[] = [];
    const r = new Progress({ label: 'x', unit: 'scans', stream: { isTTY: true, columns: 21, write: (x: string) => narrow.push(x) }, now: () => t });
    t += 1000;
    r.update(650);
    expect(narrow[0]).toBe('\rx: 650 scans, 650 sc\x1b[K');
  });
});
