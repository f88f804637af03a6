/**
 * One CARMEN line at the edges of what the parser takes (issue 17): counts, coordinates and
 * reading lists at their limits, the spellings of nan and inf, how long a quoted token may be,
 * the trailing stamps old logs leave out, PARAM's forms, the beam timing PARAM's ranges and
 * message names. Each refusal names its line and field.
 */
import { describe, expect, it } from 'vitest';
import { formatCarmenError, laserTimingOf, parseCarmenLine } from '../../../src/io/carmen/parse.js';
import type { CarmenRecord } from '../../../src/io/carmen/types.js';
import { thrownMessage } from '../failure.js';

const err = (line: string, lineNo = 7): string => thrownMessage(() => parseCarmenLine(line, lineNo));
const parse = (line: string): CarmenRecord => parseCarmenLine(line, 1)!;
const POSES = '0 0 0 0 0 0';
/** The beam timing PARAM's error message for value `v` (4 beams), or 'parsed'. */
const fails = (v: string): string => thrownMessage(() => laserTimingOf(v, 4));

describe('CARMEN counts, coordinates and readings at their limits', () => {
  it('a reading count is a whole number 0..20000', () => {
    expect(parse(`FLASER 0 ${POSES} 1 h 1`)).toMatchObject({ type: 'FLASER', ranges: new Float32Array(0) });
    expect(err(`FLASER 1.5 1 ${POSES} 1 h 1`)).toBe("line 7: FLASER: field 'num_readings': expected a count 0..20000, got '1.5'");
    const full = `FLASER 20000 ${Array(20000).fill('1').join(' ')} ${POSES} 1 h 1`;
    expect((parse(full) as Extract<CarmenRecord, { type: 'FLASER' | 'RLASER' }>).ranges.length).toBe(20000);
    expect(err(`ROBOTLASER1 0 0 0 0 0 0 0 1 1 -1 ${POSES} 0 0 0 0 0 1 h 1`)).toBe(
      "line 7: ROBOTLASER1: field 'num_remissions': expected a count 0..20000, got '-1'",
    );
  });

  it('exactly as many readings as announced, then the pose', () => {
    expect(err('FLASER 2 1 2')).toBe("line 7: FLASER: field 'x': missing (line ends early)");
    expect(err('FLASER 3 1 2')).toBe("line 7: FLASER: field 'range[2]': missing: 3 values announced, 2 fields left");
    expect(err(`FLASER 2 1 nan ${POSES} 1 h 1`)).toBe("line 7: FLASER: field 'range[1]': expected a finite number, got 'nan'");
  });

  it('coordinates up to ±100000 m', () => {
    expect(parse('ODOM 100000 -100000 0 0 0 0 1 h 1')).toMatchObject({ pose: { x: 100000, y: -100000, theta: 0 } });
    expect(err('ODOM 0 -100000.5 0 0 0 0 1 h 1')).toBe("line 7: ODOM: field 'y': -100000.5 m is farther from the origin than rumbo takes (±100000 m)");
    expect(err('TRUEPOS 0 0 0 100001 0 0 1 h 1')).toBe("line 7: TRUEPOS: field 'odom_x': 100001 m is farther from the origin than rumbo takes (±100000 m)");
    // Headings are not coordinates: any finite angle.
    expect(parse('ODOM 0 0 123456 0 0 0 1 h 1')).toMatchObject({ pose: { theta: 123456 } });
  });

  it('every spelling of nan and inf is "not finite"; a word is "not a number"', () => {
    for (const t of ['nan', '-nan', 'NaN', 'inf', '+inf', '-inf', 'INF', 'Infinity']) {
      expect(err(`ODOM ${t} 0 0 0 0 0 1 h 1`)).toBe(`line 7: ODOM: field 'x': expected a finite number, got '${t}'`);
    }
    for (const t of ['infinite', 'nanx', '--1', '0x']) {
      expect(err(`ODOM 0 0 0 0 0 0 ${t} h 1`)).toBe(`line 7: ODOM: field 'ipc_timestamp': expected a number, got '${t}'`);
    }
  });

  it('a quoted token keeps 40 characters, more are cut with an ellipsis; control characters become ?', () => {
    const forty = 'a'.repeat(40);
    expect(err(`ODOM ${forty}`)).toBe(`line 7: ODOM: field 'x': expected a number, got '${forty}'`);
    expect(err(`ODOM ${forty}b`)).toBe(`line 7: ODOM: field 'x': expected a number, got '${forty}…'`);
    expect(err('ODOM a\u001fb\u007fc\u0000')).toBe("line 7: ODOM: field 'x': expected a number, got 'a?b?c?'");
    expect(err(`ODOM 0 0 0 0 0 0 1 h 1 ${forty}zz`)).toBe(`line 7: ODOM: field 'extra[0]': unexpected extra fields from '${forty}…' (1 too many)`);
  });
});

describe('CARMEN trailing stamps', () => {
  it('host and logger stamp may be missing (old logs): host empty, logger stamp = ipc stamp', () => {
    expect(parse('ODOM 1 2 3 0.1 0.2 0.3 5.5')).toMatchObject({ stamp: 5.5, host: '', loggerStamp: 5.5, tv: 0.1, rv: 0.2, accel: 0.3 });
    expect(parse('ODOM 1 2 3 0 0 0 5.5 h')).toMatchObject({ stamp: 5.5, host: 'h', loggerStamp: 5.5 });
    expect(parse('ODOM 1 2 3 0 0 0 5.5 h 6')).toMatchObject({ stamp: 5.5, host: 'h', loggerStamp: 6 });
    expect(err('ODOM 1 2 3 0 0 0 5.5 h x')).toBe("line 7: ODOM: field 'logger_timestamp': expected a number, got 'x'");
    expect(err('ODOM 1 2 3 0 0 0 5.5 h 6 7')).toBe("line 7: ODOM: field 'extra[0]': unexpected extra fields from '7' (1 too many)");
  });
});

describe('CARMEN comments, PARAM forms and message names', () => {
  it('a comment loses its # and one space', () => {
    expect(parse('#x')).toEqual({ type: 'COMMENT', text: 'x' });
    expect(parse('   #  two')).toEqual({ type: 'COMMENT', text: ' two' });
    expect(parseCarmenLine(' \t ', 1)).toBeNull();
  });

  it('PARAM: value, value + stamp + host + logger stamp, value + host + stamp, values with spaces', () => {
    expect(parse('PARAM a v 1 h 2')).toEqual({ type: 'PARAM', name: 'a', value: 'v', stamp: 1, host: 'h', loggerStamp: 2 });
    expect(parse('PARAM a b c 1 h 2')).toEqual({ type: 'PARAM', name: 'a', value: 'b c', stamp: 1, host: 'h', loggerStamp: 2 });
    expect(parse('PARAM a 5 h 7')).toEqual({ type: 'PARAM', name: 'a', value: '5', stamp: 7, host: 'h', loggerStamp: 7 });
    expect(parse('PARAM a 1 2 3')).toEqual({ type: 'PARAM', name: 'a', value: '1 2 3' });
    expect(parse('PARAM a 1 2 3 4')).toEqual({ type: 'PARAM', name: 'a', value: '1 2 3 4' });
    expect(parse('PARAM a b')).toEqual({ type: 'PARAM', name: 'a', value: 'b' });
    expect(parse('PARAM a x y')).toEqual({ type: 'PARAM', name: 'a', value: 'x y' });
    expect(parse('PARAM a v h 2 h 3')).toEqual({ type: 'PARAM', name: 'a', value: 'v h', stamp: 2, host: 'h', loggerStamp: 3 });
  });

  it('the beam timing PARAM: |time_increment| ≤ 1 s, scan_time ≥ 0, two values', () => {
    expect(laserTimingOf('-1 0', 4)).toEqual({ timeIncrement: -1, scanTime: 0 });
    expect(laserTimingOf(' 1   0.2 ', 4)).toEqual({ timeIncrement: 1, scanTime: 0.2 });
    expect(fails('1.5 0.2')).toBe("line 4: PARAM: field 'time_increment': |time_increment| of 1.5 s between two beams is not a laser");
    expect(fails('-1.01 0.2')).toMatch(/^line 4: PARAM: field 'time_increment': \|time_increment\| of -1\.01 s/);
    expect(fails('0.001 -0.001')).toBe("line 4: PARAM: field 'scan_time': expected a time ≥ 0 [s], got '-0.001'");
    expect(fails('0.001 inf')).toBe("line 4: PARAM: field 'scan_time': expected a time ≥ 0 [s], got 'inf'");
    expect(fails('nan 0.2')).toBe("line 4: PARAM: field 'time_increment': expected a number, got 'nan'");
    expect(fails('0.001 0.2 3')).toBe("line 4: PARAM: field 'param_value': rumbo_laser_timing expects '<time_increment> <scan_time>', got '0.001 0.2 3'");
    expect(err('PARAM rumbo_laser_timing 0.001 0.2 1 h 2', 9)).toBe('parsed');
    expect(err('PARAM rumbo_laser_timing 2 0.2', 9)).toMatch(/^line 9: PARAM: field 'time_increment'/);
  });

  it('message names: letters, digits and _ not starting with a digit; others are named in the error', () => {
    expect(parse('_X1 a b')).toEqual({ type: 'OTHER', name: '_X1', fields: ['a', 'b'] });
    expect(parse('sync')).toEqual({ type: 'OTHER', name: 'sync', fields: [] });
    expect(err('1ABC 2')).toBe("line 7: field 'message_name': not a CARMEN message name: '1ABC'");
    expect(err('A-B 2')).toBe("line 7: field 'message_name': not a CARMEN message name: 'A-B'");
    expect(err('ODOM\u0001 2')).toBe("line 7: field 'message_name': not a CARMEN message name: 'ODOM?'");
  });

  it('an error without kind or field reads as just its line and message', () => {
    expect(formatCarmenError({ line: 3, message: 'boom' })).toBe('line 3: boom');
    expect(formatCarmenError({ line: 3, kind: 'ODOM', message: 'boom' })).toBe('line 3: ODOM: boom');
    expect(formatCarmenError({ line: 3, field: 'x', message: 'boom' })).toBe("line 3: field 'x': boom");
  });
});

describe('CARMEN errors name the field at every position', () => {
  // Each line's fields in order; a bad value in any one of them is reported under its name.
  const layouts: [string, string[]][] = [
    ['FLASER', ['num_readings', 'range[0]', 'x', 'y', 'theta', 'odom_x', 'odom_y', 'odom_theta', 'ipc_timestamp', 'host', 'logger_timestamp']],
    ['ODOM', ['x', 'y', 'theta', 'tv', 'rv', 'accel', 'ipc_timestamp', 'host', 'logger_timestamp']],
    ['TRUEPOS', ['true_x', 'true_y', 'true_theta', 'odom_x', 'odom_y', 'odom_theta', 'ipc_timestamp', 'host', 'logger_timestamp']],
    [
      'ROBOTLASER1',
      ['laser_type', 'start_angle', 'field_of_view', 'angular_resolution', 'maximum_range', 'accuracy', 'remission_mode', 'num_readings', 'range[0]', 'num_remissions', 'remission[0]',
        'laser_pose_x', 'laser_pose_y', 'laser_pose_theta', 'robot_pose_x', 'robot_pose_y', 'robot_pose_theta', 'tv', 'rv', 'forward_safety_dist', 'side_safety_dist', 'turn_axis',
        'ipc_timestamp', 'host', 'logger_timestamp'],
    ],
  ];
  it('FLASER, ODOM, TRUEPOS and ROBOTLASER1, field by field', () => {
    for (const [kind, fields] of layouts) {
      const good: string[] = fields.map((f) => (f.startsWith('num_') ? '1' : f === 'host' ? 'h' : '0.5'));
      expect(err(`${kind} ${good.join(' ')}`)).toBe('parsed');
      fields.forEach((field, i) => {
        if (field === 'host') return; // any word is a host
        const bad = good.slice();
        bad[i] = 'zz';
        expect(err(`${kind} ${bad.join(' ')}`)).toBe(`line 7: ${kind}: field '${field}': expected a number, got 'zz'`);
      });
    }
  });

  it('runs of spaces and tabs separate fields like one space; a comment keeps its inner spaces', () => {
    expect(parse('ODOM 1  2\t\t3 \t0 0 0   4 h 5')).toMatchObject({ pose: { x: 1, y: 2, theta: 3 }, stamp: 4, loggerStamp: 5 });
    expect(parse('#a b')).toEqual({ type: 'COMMENT', text: 'a b' });
    expect(parse('PARAM a b c h 7')).toEqual({ type: 'PARAM', name: 'a', value: 'b c', stamp: 7, host: 'h', loggerStamp: 7 });
  });

  it('the beam timing PARAM quotes at most 40 characters of a value, 20 of a field', () => {
    const long = 'y'.repeat(50);
    expect(fails(`1 2 ${long}`)).toBe(`line 4: PARAM: field 'param_value': rumbo_laser_timing expects '<time_increment> <scan_time>', got '${`1 2 ${long}`.slice(0, 40)}'`);
    expect(fails(`${long} 0.2`)).toBe(`line 4: PARAM: field 'time_increment': expected a number, got '${long.slice(0, 20)}'`);
    expect(fails(`0.1 ${long}`)).toBe(`line 4: PARAM: field 'scan_time': expected a time ≥ 0 [s], got '${long.slice(0, 20)}'`);
  });

  it('a parse error is a CarmenParseError by name too (what a stack trace or String(e) shows)', () => {
    try {
      parseCarmenLine('ODOM x', 2);
      expect.unreachable();
    } catch (e) {
      expect(String(e)).toBe("CarmenParseError: line 2: ODOM: field 'x': expected a number, got 'x'");
    }
  });
});
