import { describe, expect, it, vi } from 'vitest';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { run } from '../../src/cli/commands/lds.js';
import { CliError } from '../../src/cli/errors.js';

const capture = new URL('../vectors/xv11-capture.bin', import.meta.url).pathname;
const expected = JSON.parse(readFileSync(new URL('../vectors/xv11-capture.json', import.meta.url), 'utf8')) as Record<string, number>;

async function capture_(args: string[]): Promise<{ code: number; out: string; err: string }> {
  let out = '';
  let err = '';
  const o = vi.spyOn(process.stdout, 'write').mockImplementation((s) => ((out += String(s)), true));
  const e = vi.spyOn(process.stderr, 'write').mockImplementation((s) => ((err += String(s)), true));
  try {
    const code = await run(args);
    return { code, out, err };
  } finally {
    o.mockRestore();
    e.mockRestore();
  }
}

describe('rumbo lds decode', () => {
  it('summarises the shared capture; the last line is the JSON summary', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'rumbo-lds-'));
    const scans = join(dir, 'scans.jsonl');
    const { code, out } = await capture_(['decode', capture, '--scans', scans]);
    expect(code).toBe(0);
    const last = JSON.parse(out.trim().split('\n').at(-1)!) as Record<string, number>;
    expect(Object.keys(last).sort()).toEqual(['checksumErrors', 'invalidReadings', 'packets', 'readings', 'revolutions', 'rpmMedian', 'skippedBytes']);
    for (const k of ['packets', 'checksumErrors', 'skippedBytes', 'revolutions', 'readings', 'invalidReadings']) expect(last[k]).toBe(expected[k]);
    // The generator injected one flipped bit and one cut frame, and 37 + 5 garbage bytes.
    expect(last.checksumErrors).toBe(2);
    expect(last.rpmMedian).toBeGreaterThan(296);
    expect(last.rpmMedian).toBeLessThan(304);
    const lines = readFileSync(scans, 'utf8').trim().split('\n').map((l) => JSON.parse(l) as { ranges: (number | null)[] });
    expect(lines).toHaveLength(last.revolutions!);
    for (const l of lines) {
      expect(l.ranges).toHaveLength(360);
      expect(l.ranges.filter((r) => r !== null).length).toBeGreaterThan(300);
    }
  });

  it('says so when a file holds no LDS frames', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'rumbo-lds-'));
    const f = join(dir, 'text.bin');
    writeFileSync(f, 'hello world, this is not a capture');
    const { code, err } = await capture_(['decode', f]);
    expect(code).toBe(1);
    expect(err).toMatch(/text\.bin: no valid XV-11 frame found/);
  });

  it('rejects bad options with a clear message', async () => {
    await expect(run(['decode', capture, '--direction', 'up'])).rejects.toThrow(CliError);
    await expect(run(['decode', capture, '--direction', 'up'])).rejects.toThrow(/--direction: expected cw or ccw/);
    await expect(run(['decode'])).rejects.toThrow(/missing <capture>/);
  });
});
