import type { Point2 } from './pose.js';

/** A wall or line-map segment from (x1, y1) to (x2, y2) [m]. */
export interface Segment {
  x1: number;
  y1: number;
  x2: number;
  y2: number;
}

export function segment(x1: number, y1: number, x2: number, y2: number): Segment {
  return { x1, y1, x2, y2 };
}

export function segmentLength(s: Segment): number {
  return Math.hypot(s.x2 - s.x1, s.y2 - s.y1);
}

/** Closest point of the segment to p. */
export function closestPointOnSegment(s: Segment, p: Point2): Point2 {
  const dx = s.x2 - s.x1;
  const dy = s.y2 - s.y1;
  const len2 = dx * dx + dy * dy;
  if (len2 === 0) return { x: s.x1, y: s.y1 };
  let t = ((p.x - s.x1) * dx + (p.y - s.y1) * dy) / len2;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  return { x: s.x1 + t * dx, y: s.y1 + t * dy };
}

/** Euclidean distance from p to the segment [m]. */
export function pointSegmentDistance(s: Segment, p: Point2): number {
  return Math.sqrt(pointSegmentDistanceSq(p.x, p.y, s.x1, s.y1, s.x2, s.y2));
}

/** Squared distance from (px, py) to the segment (x1, y1)–(x2, y2) [m²]; allocation-free for hot loops. */
export function pointSegmentDistanceSq(px: number, py: number, x1: number, y1: number, x2: number, y2: number): number {
  const dx = x2 - x1;
  const dy = y2 - y1;
  const len2 = dx * dx + dy * dy;
  let t = len2 > 0 ? ((px - x1) * dx + (py - y1) * dy) / len2 : 0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  const ex = x1 + t * dx - px;
  const ey = y1 + t * dy - py;
  return ex * ex + ey * ey;
}

/**
 * Intersection of two segments, or null if they do not meet (parallel segments
 * count as not meeting, even when collinear and overlapping).
 * Returns the point and the parameters t (along a) and u (along b), both in [0, 1].
 */
export function segmentIntersection(a: Segment, b: Segment): { x: number; y: number; t: number; u: number } | null {
  const rx = a.x2 - a.x1;
  const ry = a.y2 - a.y1;
  const sx = b.x2 - b.x1;
  const sy = b.y2 - b.y1;
  const den = rx * sy - ry * sx;
  if (den === 0) return null;
  const qx = b.x1 - a.x1;
  const qy = b.y1 - a.y1;
  const t = (qx * sy - qy * sx) / den;
  const u = (qx * ry - qy * rx) / den;
  if (t < 0 || t > 1 || u < 0 || u > 1) return null;
  return { x: a.x1 + t * rx, y: a.y1 + t * ry, t, u };
}

/**
 * Distance along a ray from (ox, oy) with unit direction (dx, dy) to the segment,
 * or Infinity if the ray misses it. Allocation-free for ray casting hot loops.
 */
export function raySegmentDistance(
  ox: number,
  oy: number,
  dx: number,
  dy: number,
  x1: number,
  y1: number,
  x2: number,
  y2: number,
): number {
  const sx = x2 - x1;
  const sy = y2 - y1;
  const den = dx * sy - dy * sx;
  if (den === 0) return Infinity;
  const qx = x1 - ox;
  const qy = y1 - oy;
  const t = (qx * sy - qy * sx) / den;
  const u = (qx * dy - qy * dx) / den;
  if (t < 0 || u < 0 || u > 1) return Infinity;
  return t;
}
