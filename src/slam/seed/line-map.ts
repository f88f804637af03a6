import type { Segment } from '../../core/segment.js';
import { fitLine, normalForm, projectOntoLine, sumMoments, type Moments } from '../features/tls.js';

/**
 * The seed SLAM's map (thesis 6.3): wall segments in the map frame as [θ, ρ, X1, Y1, X2, Y2]
 * (normal-form line plus end points), grown by data association (6.3.2):
 *   - a new segment whose line matches a map segment's (θ and ρ within tolerance) and overlaps
 *     it (an end point of one lies within the other) extends the map segment to the longest
 *     extent; segments never shrink;
 *   - a matching line with no overlap (the same wall seen through a door) is added;
 *   - no match is added.
 * Changes from the thesis (docs/seed-slam.md): ρ is compared at the new segment's midpoint (the
 * distance of that midpoint to the map line), not at the origin, so the tolerance doesn't depend
 * on how far the wall is from where the robot started; an extended segment's line is refit by
 * total least squares to all points it has absorbed instead of joining the two extreme end
 * points, so noise at the ends can't tilt it; two map segments that an extension makes overlap
 * are merged.
 */

export interface LineMapParams {
  /** Line directions within this [rad] match. */
  matchAngleRad: number;
  /** Lines within this distance [m] (at the new segment's midpoint) match. */
  matchDistanceM: number;
  /** Intervals closer than this [m] along the line count as overlapping. */
  overlapMarginM: number;
  /** Cap on a segment's accumulated point count, so old observations don't freeze the line forever. */
  maxMomentPoints: number;
}

export const DEFAULT_LINE_MAP: Readonly<LineMapParams> = Object.freeze({
  matchAngleRad: (6 * Math.PI) / 180,
  matchDistanceM: 0.12,
  overlapMarginM: 0.1,
  maxMomentPoints: 2000,
});

export interface MapSegment {
  id: number;
  /** Normal direction [rad] and distance from the map origin [m]; ρ ≥ 0. */
  theta: number;
  rho: number;
  x1: number;
  y1: number;
  x2: number;
  y2: number;
  /** Point moments (map frame) the line is fit to. */
  moments: Moments;
  /** Times it was observed (created or extended). */
  hits: number;
}

/** A new observation in the map frame: the segment and its point moments. */
export interface ObservedSegment {
  theta: number;
  rho: number;
  x1: number;
  y1: number;
  x2: number;
  y2: number;
  moments: Moments;
}

export type AssociationKind = 'extended' | 'added-disjoint' | 'added-new';

export interface AssociationResult {
  kind: AssociationKind;
  /** The map segment extended or added. */
  id: number;
}

function lineAngleDiff(a: number, b: number): number {
  let d = Math.abs(a - b) % Math.PI;
  if (d > Math.PI / 2) d = Math.PI - d;
  return d;
}

function scaleMoments(m: Moments, f: number): Moments {
  return { n: m.n * f, sx: m.sx * f, sy: m.sy * f, sxx: m.sxx * f, sxy: m.sxy * f, syy: m.syy * f };
}

export class LineMap {
  readonly params: LineMapParams;
  readonly segments: MapSegment[] = [];
  version = 0;
  private nextId = 0;

  constructor(params: Partial<LineMapParams> = {}) {
    this.params = { ...DEFAULT_LINE_MAP, ...params };
  }

  /** Segments as [θ, ρ, X1, Y1, X2, Y2] rows (the thesis's representation). */
  rows(): number[][] {
    return this.segments.map((s) => [s.theta, s.rho, s.x1, s.y1, s.x2, s.y2]);
  }

  lines(): Segment[] {
    return this.segments.map((s) => ({ x1: s.x1, y1: s.y1, x2: s.x2, y2: s.y2 }));
  }

  /** Distance of (x, y) to the segment's line [m]. */
  private lineDistance(s: MapSegment, x: number, y: number): number {
    return Math.abs(Math.cos(s.theta) * x + Math.sin(s.theta) * y - s.rho);
  }

  /** Extent of (x, y) along the segment's line direction. */
  private along(s: MapSegment, x: number, y: number): number {
    return -Math.sin(s.theta) * x + Math.cos(s.theta) * y;
  }

  private interval(s: MapSegment, o: { x1: number; y1: number; x2: number; y2: number }): [number, number] {
    const a = this.along(s, o.x1, o.y1), b = this.along(s, o.x2, o.y2);
    return a < b ? [a, b] : [b, a];
  }

  /** Does the line of `o` match the map segment's (thesis 6.3.2: θ and ρ within tolerance)? */
  linesMatch(s: MapSegment, o: ObservedSegment): boolean {
    if (lineAngleDiff(s.theta, o.theta) > this.params.matchAngleRad) return false;
    const d = this.params.matchDistanceM;
    const mx = (o.x1 + o.x2) / 2, my = (o.y1 + o.y2) / 2;
    return this.lineDistance(s, mx, my) <= d;
  }

  overlaps(s: MapSegment, o: { x1: number; y1: number; x2: number; y2: number }): boolean {
    const [a1, a2] = this.interval(s, s);
    const [b1, b2] = this.interval(s, o);
    const m = this.params.overlapMarginM;
    return b1 <= a2 + m && b2 >= a1 - m;
  }

  /** Associates one observed segment with the map and extends or adds (thesis 6.3.2). */
  associate(o: ObservedSegment): AssociationResult {
    let best: MapSegment | null = null;
    let bestD = Infinity;
    let anyLineMatch = false;
    for (const s of this.segments) {
      if (!this.linesMatch(s, o)) continue;
      anyLineMatch = true;
      if (!this.overlaps(s, o)) continue;
      const d = this.lineDistance(s, (o.x1 + o.x2) / 2, (o.y1 + o.y2) / 2);
      if (d < bestD) {
        bestD = d;
        best = s;
      }
    }
    this.version++;
    if (!best) {
      const id = this.add(o);
      return { kind: anyLineMatch ? 'added-disjoint' : 'added-new', id };
    }
    this.extend(best, o);
    // The extension may now reach a collinear neighbour: merge it in.
    for (let k = this.segments.length - 1; k >= 0; k--) {
      const other = this.segments[k]!;
      if (other === best || lineAngleDiff(other.theta, best.theta) > this.params.matchAngleRad) continue;
      const mx = (other.x1 + other.x2) / 2, my = (other.y1 + other.y2) / 2;
      if (this.lineDistance(best, mx, my) > this.params.matchDistanceM || !this.overlaps(best, other)) continue;
      this.extend(best, other);
      this.segments.splice(k, 1);
    }
    return { kind: 'extended', id: best.id };
  }

  add(o: ObservedSegment): number {
    const id = this.nextId++;
    this.segments.push({ id, theta: o.theta, rho: o.rho, x1: o.x1, y1: o.y1, x2: o.x2, y2: o.y2, moments: { ...o.moments }, hits: 1 });
    this.version++;
    return id;
  }

  /** Grows s to cover o: refit the line to both point sets, keep the longest extent. */
  private extend(s: MapSegment, o: { x1: number; y1: number; x2: number; y2: number; moments: Moments }): void {
    let m = sumMoments(s.moments, o.moments);
    if (m.n > this.params.maxMomentPoints) m = scaleMoments(m, this.params.maxMomentPoints / m.n);
    const f = fitLine(m);
    const nf = normalForm(f.theta, f.rho);
    const ends = [
      projectOntoLine(nf.theta, nf.rho, s.x1, s.y1),
      projectOntoLine(nf.theta, nf.rho, s.x2, s.y2),
      projectOntoLine(nf.theta, nf.rho, o.x1, o.y1),
      projectOntoLine(nf.theta, nf.rho, o.x2, o.y2),
    ];
    const ux = -Math.sin(nf.theta), uy = Math.cos(nf.theta);
    let lo = ends[0]!, hi = ends[0]!;
    let tlo = Infinity, thi = -Infinity;
    for (const e of ends) {
      const t = ux * e.x + uy * e.y;
      if (t < tlo) { tlo = t; lo = e; }
      if (t > thi) { thi = t; hi = e; }
    }
    s.theta = nf.theta;
    s.rho = nf.rho;
    s.x1 = lo.x; s.y1 = lo.y; s.x2 = hi.x; s.y2 = hi.y;
    s.moments = m;
    s.hits++;
  }
}
