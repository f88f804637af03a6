import { describe, expect, it } from 'vitest';
import { TempBuffer } from '@mcap/core';
import { RunMcapWriter, stepOfFrame, type GridSource, type RunStep } from '../../src/io/mcap/index.js';
import { runMission } from '../../src/pilot/mission.js';
import { getPreset } from '../../src/scene/presets.js';
import { mcapFileName, RECORD_GRID_BYTES_PER_S, RECORD_GRID_PERIOD_S, recordingFullMessage, SessionRecorder } from '../../src/ui/run/session-recorder.js';
import { readMcap } from '../io/mcap/mcap-reader.js';

/** A short grid-SLAM mission on the seed floor: its steps and each step's map (copied as it was). */
async function mission(seconds: number): Promise<{ steps: RunStep[]; maps: { version: number; grid: ReturnType<GridSource['grid']> }[] }> {
  const steps: RunStep[] = [];
  const maps: { version: number; grid: ReturnType<GridSource['grid']> }[] = [];
  await runMission(getPreset('seed-floor')!, {
    planner: 'grid',
    slam: 'grid',
    seed: 5,
    maxSeconds: seconds,
    skipShortest: true,
    onStep: (f, map) => {
      steps.push(stepOfFrame(f));
      const g = map.grid();
      maps.push({ version: map.version, grid: { ...g, data: g.data.slice() } });
    },
  });
  return { steps, maps };
}

const sourceOf = (m: { version: number; grid: ReturnType<GridSource['grid']> }): GridSource => ({ version: m.version, grid: () => m.grid });

describe('the app session recording (MCAP export)', async () => {
  const run = await mission(25);

  it('exports the same file the MCAP writer writes live over the run, byte for byte', async () => {
    const rec = new SessionRecorder();
    const sink = new TempBuffer();
    const live = await RunMcapWriter.create(sink, { gridPeriodS: RECORD_GRID_PERIOD_S, gridBytesPerS: RECORD_GRID_BYTES_PER_S, metadata: { scene: 'seed-floor' } });
    run.steps.forEach((s, i) => {
      expect(rec.add(s, sourceOf(run.maps[i]!))).toBe('recorded');
      void live.step(s, sourceOf(run.maps[i]!));
    });
    const last = sourceOf(run.maps.at(-1)!);
    await live.close(last);
    const exported = await rec.toMcap({ metadata: { scene: 'seed-floor' }, liveMap: last });
    expect(exported.bytes.length).toBe(sink.get().length);
    expect(Buffer.from(exported.bytes).equals(Buffer.from(sink.get()))).toBe(true);

    const file = readMcap(exported.bytes);
    expect(file.complete).toBe(true);
    const count = (topic: string): number => file.messages.filter((m) => m.topic === topic).length;
    expect(count('/scan')).toBe(run.steps.length);
    expect(count('/ground_truth/pose')).toBe(run.steps.length);
    expect(count('/map')).toBe(exported.counts.map);
    // The map as it grows: the seed floor's (~40 kB) every few simulated seconds.
    expect(count('/map')).toBeGreaterThanOrEqual(5);
    expect(rec.summary()).toMatchObject({ scans: run.steps.length, capped: false });
  });

  it('an export mid-run leaves the recording going: the next export has the later steps too', async () => {
    const rec = new SessionRecorder();
    const half = Math.floor(run.steps.length / 2);
    for (let i = 0; i < half; i++) rec.add(run.steps[i]!, sourceOf(run.maps[i]!));
    const pending = rec.toMcap({ liveMap: sourceOf(run.maps[half - 1]!) });
    // Steps arriving while the file is written belong to the next export.
    for (let i = half; i < run.steps.length; i++) rec.add(run.steps[i]!, sourceOf(run.maps[i]!));
    const first = readMcap((await pending).bytes);
    const second = readMcap((await rec.toMcap()).bytes);
    expect(first.messages.filter((m) => m.topic === '/scan')).toHaveLength(half);
    expect(second.messages.filter((m) => m.topic === '/scan')).toHaveLength(run.steps.length);
  });

  it('stops at its cap, says so, and the file holds the first part of the run within the cap', async () => {
    const cap = 400_000;
    const rec = new SessionRecorder(cap);
    const results = run.steps.map((s, i) => rec.add(s, sourceOf(run.maps[i]!)));
    const filled = results.indexOf('filled');
    expect(filled).toBeGreaterThan(10);
    expect(results.slice(0, filled).every((r) => r === 'recorded')).toBe(true);
    expect(results.slice(filled + 1).every((r) => r === 'full')).toBe(true);
    const sum = rec.summary();
    expect(sum).toMatchObject({ scans: filled + 1, capped: true });
    expect(sum.lastStamp).toBe(run.steps[filled]!.stamp);
    expect(recordingFullMessage(sum, cap)).toBe(
      `The MCAP recording reached its 0.4 MB cap after ${filled + 1} scans (${(sum.lastStamp - sum.firstStamp).toFixed(1)} s): an export holds those; the run goes on unrecorded.`,
    );
    // The live map is later than the recording: a capped file ends with the map of its last step.
    const { bytes } = await rec.toMcap({ liveMap: sourceOf(run.maps.at(-1)!) });
    const file = readMcap(bytes);
    const scans = file.messages.filter((m) => m.topic === '/scan');
    expect(scans).toHaveLength(filled + 1);
    const maps = file.messages.filter((m) => m.topic === '/map');
    const lastMap = maps.at(-1)!.msg as { data: Int8Array };
    expect(Array.from(lastMap.data)).toEqual(Array.from(run.maps[filled]!.grid.data));
    // The estimate keeps the file near the cap: within 15 % of it.
    expect(bytes.length).toBeLessThan(cap * 1.15);
    expect(bytes.length).toBeGreaterThan(cap * 0.85);
  });

  it('names the file after the scene and seed, or the log', () => {
    expect(mcapFileName({ kind: 'sim', scene: 'Seed floor (thesis)', seed: 7 })).toBe('seed-floor-thesis-seed7.mcap');
    expect(mcapFileName({ kind: 'robot', scene: 'Office', seed: 1 })).toBe('robot-office.mcap');
    expect(mcapFileName({ kind: 'replay', log: 'aces-corrected.log.gz' })).toBe('aces-corrected.mcap');
    expect(mcapFileName({ kind: 'replay', log: 'intel.clf' })).toBe('intel.mcap');
  });
});
