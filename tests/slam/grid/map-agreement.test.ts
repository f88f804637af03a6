// A hall that looks alike under a half turn: a scan from one lane matches the other lane turned
// round, but the maps behind those scans do not agree, and that is what must refuse the join.
import { describe, expect, it } from 'vitest';
import { compose, inverse, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { qualityAt } from '../../../src/slam/grid/gauss-newton-matcher.js';
import { agreementAt, cellMapOf, mapAgreement, mapsDisagree, type PlacedMap } from '../../../src/slam/grid/map-agreement.js';
import type { MatchGrid } from '../../../src/slam/grid/match-grid.js';
import { DEFAULT_GRID_SLAM_PARAMS as P } from '../../../src/slam/grid/params.js';
import { prepareScan } from '../../../src/slam/grid/scan-points.js';
import { fineField, gridFrom } from './helpers.js';
import { box, castScan, type Wall } from './synthetic.js';

/**
 * 14 × 6 m, a middle wall at y = 3 from the west wall to x = 10 (a way round at the east end),
 * and a pillar in each lane. A half turn about the centre (7, 3) maps the box onto itself and
 * the middle wall onto one from x = 4 to the east wall: the lanes' middles look alike, their
 * ends do not.
 */
function hall(): Wall[] {
  return [...box(0, 0, 14, 6), [0, 3, 10, 3], ...box(2.8, 1.3, 3.2, 1.7), ...box(9.8, 4.3, 10.2, 4.7)];
}

const HALF_TURN: Pose2 = { x: 14, y: 6, theta: Math.PI };

/** A map of one lane from x0 to x1, scans every 0.25 m along it (range 8 m, as a submap sees). */
function laneMap(walls: Wall[], y: number, theta: number, rng: Rng, x0 = 1, x1 = 9) {
  const scans = [];
  for (let x = x0; x <= x1; x += 0.25) {
    const pose = { x: theta === 0 ? x : 14 - x, y, theta };
    scans.push({ scan: castScan(walls, pose, { rangeMax: 8, sigma: 0.005, rng }), pose });
  }
  return fineField(gridFrom(scans));
}

describe('map agreement', () => {
  const walls = hall();
  const rng = new Rng(3);
  const lower = laneMap(walls, 1.5, 0, rng);
  const upper = laneMap(walls, 4.5, Math.PI, rng);

  it('a scan from the upper lane matches the lower lane turned round (the lookalike a scan cannot tell)', () => {
    const at: Pose2 = { x: 8, y: 4.5, theta: Math.PI };
    const pts = prepareScan(castScan(walls, at, { rangeMax: 3.5 }), P.maxRange, P.clearDistance, P.matchPoints).match;
    const twin = compose(HALF_TURN, at);
    const q = qualityAt(lower, pts, twin.x, twin.y, twin.theta);
    expect(q.overlap).toBeGreaterThan(0.6);
    expect(q.knownScore).toBeGreaterThan(0.9);
  });

  it('the two lanes placed as they are agree; placed by the half turn, they disagree', () => {
    const truth = mapAgreement(cellMapOf(lower), cellMapOf(upper), { x: 0, y: 0, theta: 0 });
    expect(truth.agree).toBeGreaterThan(300);
    expect(mapsDisagree(truth)).toBe(false);
    const twin = mapAgreement(cellMapOf(lower), cellMapOf(upper), HALF_TURN);
    expect(twin.agree).toBeGreaterThan(300);
    expect(mapsDisagree(twin)).toBe(true);
  });

  it('a map agrees with itself moved into another frame and placed back', () => {
    const moved: Pose2 = { x: 3.2, y: -1.1, theta: 0.7 };
    // The lower lane's scans taken in a frame `moved` away: that map placed by `moved` is the lower lane.
    const scans = [];
    for (let x = 1; x <= 9; x += 0.25) {
      const pose = { x, y: 1.5, theta: 0 };
      const inFrame = compose(inverse(moved), pose);
      scans.push({ scan: castScan(walls, pose, { rangeMax: 8, sigma: 0.005, rng }), pose: inFrame });
    }
    const other = cellMapOf(fineField(gridFrom(scans)));
    const a = mapAgreement(cellMapOf(lower), other, moved);
    expect(a.agree).toBeGreaterThan(300);
    expect(a.conflict).toBeLessThan(0.01 * a.agree);
    expect(mapsDisagree(mapAgreement(cellMapOf(lower), other, { ...moved, x: moved.x + 0.5 }))).toBe(true);
  });

  it('one lane shifted onto the other (alike but for the pillars and the way round): the submaps at the join say so', () => {
    // Each part is two submaps: a lane's west and east halves.
    const placed = (f: MatchGrid, toCommon: Pose2): PlacedMap => ({ extent: f, toCommon, cells: () => cellMapOf(f) });
    const id = { x: 0, y: 0, theta: 0 };
    const lowerPart = [laneMap(walls, 1.5, 0, rng, 1, 5), laneMap(walls, 1.5, 0, rng, 5, 9)].map((f) => placed(f, id));
    const upperHalves = [laneMap(walls, 4.5, Math.PI, rng, 1, 5), laneMap(walls, 4.5, Math.PI, rng, 5, 9)];
    const truth = agreementAt(lowerPart, upperHalves.map((f) => placed(f, id)), { x: 7, y: 3 });
    expect(truth.agree).toBeGreaterThan(1000);
    expect(mapsDisagree(truth)).toBe(false);
    // The upper lane placed on the lower one (its middle wall on the outer wall, the outer on the middle), joined at (7, 1.5).
    const shifted = agreementAt(lowerPart, upperHalves.map((f) => placed(f, { x: 0, y: -3, theta: 0 })), { x: 7, y: 1.5 });
    expect(shifted.agree).toBeGreaterThan(1000);
    expect(mapsDisagree(shifted)).toBe(true);
    // A join at a place neither part holds compares nothing, and says nothing.
    expect(agreementAt(lowerPart, upperHalves.map((f) => placed(f, id)), { x: 40, y: 3 })).toEqual({ agree: 0, conflict: 0 });
  });

  it('too few compared cells say nothing', () => {
    expect(mapsDisagree({ agree: 50, conflict: 100 })).toBe(false);
    expect(mapsDisagree({ agree: 1000, conflict: 50 })).toBe(false);
    expect(mapsDisagree({ agree: 1000, conflict: 80 })).toBe(true);
  });
});
