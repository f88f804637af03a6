// CarmenRecorder: every closed-loop run is also a CARMEN log that `rumbo slam` and `rumbo eval`
// read back. What a user relies on: the robot's PARAMs come first, values stay one field each
// (no spaces), every step is an ODOM + ROBOTLASER1 (+ TRUEPOS) with this recorder's host, the
// outcome is written once, and `records` counts what reached the sink.
import { describe, expect, it } from 'vitest';
import { DEFAULT_ROBOT } from '../../src/core/params.js';
import type { Pose2 } from '../../src/core/pose.js';
import { formatCarmenRecord, parseCarmenLine } from '../../src/io/carmen/index.js';
import type { CarmenRecord } from '../../src/io/carmen/types.js';
import type { PilotFrame } from '../../src/pilot/frame.js';
import { CarmenRecorder } from '../../src/pilot/recorder.js';

function frameAt(stamp: number, outcome?: PilotFrame['outcome']): PilotFrame {
  const scan = { stamp, angleMin: -Math.PI, angleIncrement: Math.PI / 2, rangeMin: 0.1, rangeMax: 6, ranges: Float32Array.from([1, 2, Number.NaN, 4]) };
  // Only what the recorder reads is filled in (the command, the scan, the outcome).
  return { command: { left: 0.2, right: 0.3 }, scan, outcome } as unknown as PilotFrame;
}

const odom: Pose2 = { x: 1, y: 2, theta: 0.5 };
const truth: Pose2 = { x: 1.1, y: 2.1, theta: 0.4 };

describe('CarmenRecorder', () => {
  it('starts with the robot as PARAMs, values without spaces, then the caller\'s', () => {
    const out: CarmenRecord[] = [];
    const rec = new CarmenRecorder((r) => out.push(r), DEFAULT_ROBOT);
    rec.header({ scene: 'two  rooms\tand a door', seed: 7 });
    const params = out.map((r) => (r.type === 'PARAM' ? [r.name, r.value] : null));
    expect(params).toEqual([
      ['robot_wheel_base', String(DEFAULT_ROBOT.wheelBase)],
      ['robot_body_radius', String(DEFAULT_ROBOT.bodyRadius)],
      // Each run of white space becomes one underscore: the value stays one field.
      ['scene', 'two_rooms_and_a_door'],
      ['seed', '7'],
    ]);
    // Written out and read back, each PARAM keeps its value.
    for (const r of out) {
      const back = parseCarmenLine(formatCarmenRecord(r), 1);
      expect(back).toMatchObject({ type: 'PARAM', name: (r as { name: string }).name, value: (r as { value: string }).value });
    }
    expect(rec.records).toBe(out.length);
  });

  it('writes each step as ODOM, ROBOTLASER1 and TRUEPOS under its host, and the outcome once', () => {
    const out: CarmenRecord[] = [];
    const rec = new CarmenRecorder((r) => out.push(r), DEFAULT_ROBOT);
    rec.frame(frameAt(0.2), { odometryRaw: odom, truthWorld: truth });
    const perStep = out.length;
    const types = out.map((r) => r.type);
    expect(types).toContain('ODOM');
    expect(types).toContain('ROBOTLASER1');
    expect(types).toContain('TRUEPOS');
    for (const r of out) if ('host' in r) expect(r.host).toBe('rumbo-pilot');
    const o = out.find((r) => r.type === 'ODOM') as Extract<CarmenRecord, { type: 'ODOM' }>;
    expect(o.pose).toEqual(odom);
    // The wheel command as a twist: v = (l + r) / 2, ω = (r − l) / wheel base.
    expect(o.tv).toBeCloseTo(0.25, 12);
    expect(o.rv).toBeCloseTo(0.1 / DEFAULT_ROBOT.wheelBase, 12);
    expect(out.some((r) => r.type === 'COMMENT')).toBe(false);

    const outcome = { kind: 'reached' as const, reason: 'goal within 0.1 m' };
    rec.frame(frameAt(0.4, outcome), { odometryRaw: odom, truthWorld: truth });
    rec.frame(frameAt(0.6, outcome), { odometryRaw: odom, truthWorld: truth });
    const comments = out.filter((r) => r.type === 'COMMENT');
    expect(comments).toEqual([{ type: 'COMMENT', text: 'outcome reached: goal within 0.1 m' }]);
    // Three steps, one comment; the count is what the sink got.
    expect(out.length).toBe(3 * perStep + 1);
    expect(rec.records).toBe(out.length);
  });

  it('names its own host when given one, and leaves TRUEPOS out without truth', () => {
    const out: CarmenRecord[] = [];
    const rec = new CarmenRecorder((r) => out.push(r), DEFAULT_ROBOT, 'due-usb');
    rec.frame(frameAt(0.2), { odometryRaw: odom });
    expect(out.map((r) => r.type)).not.toContain('TRUEPOS');
    const hosts = out.filter((r) => 'host' in r).map((r) => (r as { host: string }).host);
    expect(hosts.length).toBeGreaterThan(0);
    expect(new Set(hosts)).toEqual(new Set(['due-usb']));
  });
});
