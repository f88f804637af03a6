/**
 * narrowSteer / freeAlong at their exact bounds: how far a disc can travel among scan returns,
 * which direction wins (the path's, the nearer, the less turning, the most open), when the robot
 * drives, creeps, turns on the spot or backs up, and at what speeds and turn rates.
 *
 * Most scenes are a "cross": one return on each of the robot-frame axes (ahead, left, right,
 * behind), searched at three directions (-90°, 0°, +90°). A return on one axis lies farther than
 * the disc's radius from the other axes (or behind them), so each direction's free travel is
 * just (distance of its return − radius), reasoned independently of the code. Where a bound is
 * tested exactly, the radius is 2⁻⁷ m and the distances lie in one binade, so those differences
 * are exact in binary.
 */
import { describe, expect, it } from 'vitest';
import { DEFAULT_NARROW_STEER, freeAlong, narrowSteer, type NarrowSteerOptions } from '../../src/planner/narrow-steer.js';

const HALF_PI = Math.PI / 2;
/** A radius exact in binary (its square and square root too). */
const R_EXACT = 2 ** -7;

/** Three directions: right (-90°), ahead, left (+90°). */
const crossOpts = (radius: number, more: Partial<NarrowSteerOptions> = {}): NarrowSteerOptions => ({
  ...DEFAULT_NARROW_STEER,
  radius,
  speed: 0.1,
  span: HALF_PI,
  step: HALF_PI,
  ...more,
});

/** One return per axis, each at (wanted free travel + radius); an absent axis has no return (free for ever). */
function cross(radius: number, free: { ahead?: number; left?: number; right?: number; behind?: number }): Float64Array {
  const pts: number[] = [];
  if (free.ahead !== undefined) pts.push(free.ahead + radius, 0);
  if (free.left !== undefined) pts.push(0, free.left + radius);
  if (free.right !== undefined) pts.push(0, -(free.right + radius));
  if (free.behind !== undefined) pts.push(-(free.behind + radius), 0);
  return Float64Array.from(pts);
}

describe('freeAlong: straight travel of a disc among returns', () => {
  it('a return dead ahead: the disc stops when its rim reaches it (distance − radius)', () => {
    expect(freeAlong(Float64Array.of(1, 0), 0, 0.1)).toBeCloseTo(0.9, 12);
  });

  it('measures along the given direction: a return on the left blocks travel to the left, not ahead', () => {
    const left = Float64Array.of(0, 1);
    expect(freeAlong(left, HALF_PI, 0.1)).toBeCloseTo(0.9, 12);
    expect(freeAlong(left, 0, 0.1)).toBe(Infinity);
    // 30° to the right of the axis, 1 m out: the direction -30° meets it head on.
    const a = -Math.PI / 6;
    expect(freeAlong(Float64Array.of(Math.cos(a), Math.sin(a)), a, 0.1)).toBeCloseTo(0.9, 12);
    expect(freeAlong(Float64Array.of(Math.cos(a), Math.sin(a)), -a, 0.1)).toBe(Infinity);
  });

  it('a return off the line of travel but within the radius is met where it touches the rim', () => {
    // (t − 1)² + 0.06² = 0.1² → t = 1 − 0.08.
    expect(freeAlong(Float64Array.of(1, 0.06), 0, 0.1)).toBeCloseTo(0.92, 12);
    // The second of two returns counts as much as the first: nearest wins.
    expect(freeAlong(Float64Array.of(2, 0, 0.5, -0.06), 0, 0.1)).toBeCloseTo(0.42, 12);
  });

  it('a return exactly abreast of the centre does not block (the disc moves away from it); one just ahead does', () => {
    expect(freeAlong(Float64Array.of(0, 0.05), 0, 0.1)).toBe(Infinity);
    expect(freeAlong(Float64Array.of(0.01, 0.05), 0, 0.1)).toBe(0);
    expect(freeAlong(Float64Array.of(-0.5, 0), 0, 0.1)).toBe(Infinity);
  });

  it('a return exactly one radius off the line is grazed, not hit', () => {
    // 0.125² is exact: py² = r² on the dot.
    expect(freeAlong(Float64Array.of(1, 0.125), 0, 0.125)).toBe(Infinity);
    expect(freeAlong(Float64Array.of(1, -0.125), 0, 0.125)).toBe(Infinity);
    expect(freeAlong(Float64Array.of(1, 0.12), 0, 0.125)).toBeLessThan(1);
  });
});

describe('narrowSteer: which direction is chosen', () => {
  it('the path direction open: drives straight at full speed', () => {
    const st = narrowSteer(cross(0.125, { ahead: 1, left: 0.1, right: 0.1 }), 0, 1, crossOpts(0.125));
    expect(st).toEqual({ v: 0.1, w: 0, dir: 0, action: 'through' });
  });

  it('a direction open exactly for the reach counts as open', () => {
    // reach 0.5, radius 0.125: a return at 0.625 leaves exactly 0.5 m.
    const pts = cross(0.125, { ahead: 0.5, left: 0.1, right: 0.1 });
    expect(freeAlong(pts, 0, 0.125)).toBe(0.5);
    const st = narrowSteer(pts, 0, 1, crossOpts(0.125, { reach: 0.5 }));
    expect(st.action).toBe('through');
    expect(st.v).toBe(0.1);
  });

  it('a goal nearer than the reach needs only its distance open (but at least 0.1 m)', () => {
    const pts = cross(0.125, { ahead: 0.3, left: 0.1, right: 0.1 });
    // Goal 0.2 m away: 0.3 m free is enough.
    expect(narrowSteer(pts, 0, 0.2, crossOpts(0.125)).action).toBe('through');
    // Goal 1 m away: the full 0.45 m reach is wanted, so only creeping.
    expect(narrowSteer(pts, 0, 1, crossOpts(0.125)).action).toBe('creeping');
    // Goal 1 cm away: still 0.1 m wanted; 8 cm free is not enough.
    const short = cross(0.125, { ahead: 0.08, left: 0.01, right: 0.01 });
    expect(narrowSteer(short, 0, 0.01, crossOpts(0.125)).action).toBe('creeping');
  });

  it('searches out to the last direction of the span: the only open one is +90°, so it turns left', () => {
    const st = narrowSteer(cross(0.125, { ahead: 0.1, right: 0.1 }), 0, 1, crossOpts(0.125));
    expect(st.dir).toBe(HALF_PI);
    expect(st.action).toBe('turning');
    expect(st.v).toBe(0);
    // 2 × 90° is past the cap: the top turn rate, to the left.
    expect(st.w).toBe(0.8);
  });

  it('of two open directions equally far from the path, takes the one needing less turning; turns at gain × angle', () => {
    // Directions path−0.2, path, path+0.2 rad; a return 0.3 m along the path blocks it only
    // (0.3·sin 0.2 = 6 cm off the neighbours' lines, beyond the 5 cm radius).
    const o = crossOpts(0.05, { span: 0.2, step: 0.2 });
    for (const side of [1, -1]) {
      const g = 0.3 * side;
      const st = narrowSteer(Float64Array.of(0.3 * Math.cos(g), 0.3 * Math.sin(g)), g, 1, o);
      // 0.1 rad towards the path's side, not 0.5: more than the 4° alignment, so turn on the spot first.
      expect(st.dir).toBeCloseTo(0.1 * side, 12);
      expect(st.action).toBe('turning');
      expect(st.v).toBe(0);
      expect(st.w).toBeCloseTo(0.2 * side, 12);
    }
  });

  it('an exact tie (both sides open, equally far from a blocked path) goes to the right-hand one, the first searched', () => {
    // A convention rather than a need, pinned so that changing the tie order is a deliberate act.
    const st = narrowSteer(cross(0.125, { ahead: 0.1 }), 0, 1, crossOpts(0.125));
    expect(st.dir).toBe(-HALF_PI);
    expect(st.w).toBe(-0.8);
  });
});

describe('narrowSteer: nothing open for the reach', () => {
  it('creeps at half speed along the most open direction when it is straight ahead', () => {
    const st = narrowSteer(cross(0.125, { ahead: 0.2, left: 0.1, right: 0.1 }), 0, 1, crossOpts(0.125));
    expect(st).toEqual({ v: 0.05, w: 0, dir: 0, action: 'creeping' });
  });

  it('turns on the spot towards the most open direction when it lies to a side', () => {
    const left = narrowSteer(cross(0.125, { ahead: 0.1, left: 0.3, right: 0.2 }), 0, 1, crossOpts(0.125));
    expect(left).toMatchObject({ v: 0, w: 0.8, dir: HALF_PI, action: 'turning' });
    const right = narrowSteer(cross(0.125, { ahead: 0.1, left: 0.2, right: 0.3 }), 0, 1, crossOpts(0.125));
    expect(right).toMatchObject({ v: 0, w: -0.8, dir: -HALF_PI, action: 'turning' });
  });

  it('two sides equally open: the right-hand one; a side only 1e-6 m more open is still a tie, 2e-6 m is not', () => {
    const r = R_EXACT;
    const a = 0.052;
    const o = crossOpts(r);
    const tie = cross(r, { ahead: 0.02, left: a, right: a });
    expect(narrowSteer(tie, 0, 1, o).dir).toBe(-HALF_PI);
    const within = cross(r, { ahead: 0.02, left: a + 1e-6, right: a });
    expect(freeAlong(within, HALF_PI, r)).toBe(freeAlong(within, -HALF_PI, r) + 1e-6);
    expect(narrowSteer(within, 0, 1, o).dir).toBe(-HALF_PI);
    const beyond = cross(r, { ahead: 0.02, left: a + 2e-6, right: a });
    expect(narrowSteer(beyond, 0, 1, o).dir).toBe(HALF_PI);
  });

  it('the most open direction free exactly 5 cm (the creep distance) still creeps, ahead clear exactly that far', () => {
    const r = R_EXACT;
    const pts = cross(r, { ahead: 0.05, left: 0.02, right: 0.02 });
    expect(freeAlong(pts, 0, r)).toBe(0.05);
    expect(narrowSteer(pts, 0, 1, crossOpts(r))).toEqual({ v: 0.05, w: 0, dir: 0, action: 'creeping' });
  });

  it('boxed in ahead with room behind: backs straight out at half speed', () => {
    const st = narrowSteer(cross(0.125, { ahead: 0.02, left: 0.03, right: 0.01 }), 0, 1, crossOpts(0.125));
    expect(st.action).toBe('backing');
    expect(st.v).toBe(-0.05);
    expect(st.w).toBe(0);
  });

  it('backs up when the room behind is exactly 5 cm', () => {
    const r = R_EXACT;
    const pts = cross(r, { ahead: 0.02, left: 0.03, right: 0.01, behind: 0.05 });
    expect(freeAlong(pts, Math.PI, r)).toBe(0.05);
    expect(narrowSteer(pts, 0, 1, crossOpts(r)).action).toBe('backing');
  });

  it('boxed in all round: turns on the spot towards the most open side instead of backing into a wall', () => {
    const st = narrowSteer(cross(0.125, { ahead: 0.02, left: 0.04, right: 0.02, behind: 0.02 }), 0, 1, crossOpts(0.125));
    expect(st).toMatchObject({ v: 0, w: 0.8, dir: HALF_PI, action: 'turning' });
  });
});

describe('narrowSteer: when it drives', () => {
  it('heading off the chosen direction by exactly the alignment tolerance: drives', () => {
    // Tolerance 90°, the only open direction +90°.
    const o = crossOpts(0.125, { aligned: HALF_PI });
    const st = narrowSteer(cross(0.125, { ahead: 0.2, right: 0.1 }), 0, 1, o);
    expect(st).toEqual({ v: 0.1, w: 0.8, dir: HALF_PI, action: 'through' });
  });

  it('facing an open direction, but a return within 5 cm straight ahead: turns first', () => {
    const o = crossOpts(0.125, { aligned: HALF_PI });
    const st = narrowSteer(cross(0.125, { ahead: 0.03, right: 0.1 }), 0, 1, o);
    expect(st).toMatchObject({ v: 0, dir: HALF_PI, action: 'turning' });
  });

  it('with a reach shorter than the creep distance, a direction open for it is driven through, not taken as boxed in', () => {
    // reach 3 cm: 4 cm free ahead is open, though less than the 5 cm creep distance.
    const st = narrowSteer(cross(0.125, { ahead: 0.04, left: 0.01, right: 0.01 }), 0, 1, crossOpts(0.125, { reach: 0.03 }));
    expect(st).toEqual({ v: 0.1, w: 0, dir: 0, action: 'through' });
  });
});
