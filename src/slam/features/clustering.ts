/**
 * Clustering of a scan by the gap between consecutive points (thesis 6.2.1). A new cluster
 * starts where two consecutive valid points are farther apart than a threshold that grows with
 * range: the adaptive breakpoint of Borges & Aldon (2004),
 *   D_max = r · sin(Δφ) / sin(λ − Δφ) + gapNoiseM,
 * where r is the range of the earlier point, Δφ the angle between the two beams and λ the
 * shallowest wall incidence still taken as one surface. A fixed threshold (the thesis's) would
 * shatter far walls, whose beams land r·Δφ apart, or merge near objects. Clusters with fewer
 * than minPoints points are dropped (thesis 6.2.1: "no cuenten con un número de puntos suficiente").
 */

export interface ClusteringParams {
  /** λ [rad]: walls seen at a shallower angle than this split into clusters. */
  incidenceRad: number;
  /** Added to the adaptive gap [m]: about 3σ of the range noise. */
  gapNoiseM: number;
  /** Never split below this gap [m]. */
  minGapM: number;
  /** Never join above this gap [m]. */
  maxGapM: number;
  /** Clusters with fewer points are dropped. */
  minPoints: number;
  /**
   * More consecutive beams than this without a return between two points split them: the beams
   * looked through a gap (into the distance, beyond the range), and a wall must not be drawn
   * across it however close its two sides are. One missing beam is a dropout.
   */
  maxMissingBeams: number;
}

export const DEFAULT_CLUSTERING: Readonly<ClusteringParams> = Object.freeze({
  incidenceRad: (10 * Math.PI) / 180, // Borges & Aldon's λ = 10°
  gapNoiseM: 0.03, // 3σ of a 1 cm LDS / SICK range noise
  minGapM: 0.05,
  maxGapM: 0.5, // below a doorway (≥ 0.6 m): a wall seen at a grazing angle must not close a door
  minPoints: 5,
  maxMissingBeams: 1,
});

/** A run of consecutive points [start, end) in the point arrays, and why it was kept. */
export interface Cluster {
  start: number;
  end: number;
}

export interface ClusteringResult {
  /** Kept clusters, in scan order. */
  clusters: Cluster[];
  /** Clusters dropped for having too few points. */
  dropped: Cluster[];
}

/**
 * Clusters packed points [x0, y0, x1, y1, …] given in beam order with their beam angles [rad]
 * and ranges [m]. When the scan is a full circle the first and last runs are not joined: the
 * caller starts the arrays at a gap (see scanPoints) so no cluster crosses the seam.
 * `beamStep` [rad], the scan's angle increment, lets missing beams split clusters
 * (maxMissingBeams); without it only the distance between points does.
 */
export function clusterPoints(
  xy: Float64Array,
  angles: Float64Array,
  ranges: Float64Array,
  params: Partial<ClusteringParams> = {},
  beamStep?: number,
): ClusteringResult {
  const p = { ...DEFAULT_CLUSTERING, ...params };
  const n = ranges.length;
  const clusters: Cluster[] = [];
  const dropped: Cluster[] = [];
  if (n === 0) return { clusters, dropped };
  const k = 1 / Math.sin(p.incidenceRad);
  // Half a beam of slack on the angle between two points that are maxMissingBeams + 1 beams apart.
  const maxStep = beamStep ? Math.abs(beamStep) * (p.maxMissingBeams + 1.5) : Infinity;
  let start = 0;
  const close = (end: number): void => {
    (end - start >= p.minPoints ? clusters : dropped).push({ start, end });
    start = end;
  };
  for (let i = 1; i < n; i++) {
    const dphi = Math.abs(angles[i]! - angles[i - 1]!);
    const r = Math.min(ranges[i]!, ranges[i - 1]!);
    // sin(λ − Δφ) ≈ sin λ for the small Δφ of a laser; keep the exact form when beams are missing.
    const s = Math.sin(p.incidenceRad - dphi);
    const adaptive = s > 0 ? (r * Math.sin(dphi)) / s : Infinity;
    const thr = Math.min(p.maxGapM, Math.max(p.minGapM, (s > 0 ? adaptive : r * Math.sin(dphi) * k) + p.gapNoiseM));
    const dx = xy[2 * i]! - xy[2 * i - 2]!;
    const dy = xy[2 * i + 1]! - xy[2 * i - 1]!;
    if (dx * dx + dy * dy > thr * thr || dphi > maxStep) close(i);
  }
  close(n);
  return { clusters, dropped };
}
