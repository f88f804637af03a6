/** Angle helpers. Radians everywhere, counter-clockwise positive (REP-103). */

export const TWO_PI = 2 * Math.PI;

/** Wraps an angle to [-π, π). */
export function wrapAngle(a: number): number {
  if (a >= -Math.PI && a < Math.PI) return a;
  const w = a - TWO_PI * Math.floor((a + Math.PI) / TWO_PI);
  return w >= Math.PI ? w - TWO_PI : w;
}

/** Signed shortest difference a − b, in [-π, π). */
export function angleDiff(a: number, b: number): number {
  return wrapAngle(a - b);
}

export function degToRad(deg: number): number {
  return (deg * Math.PI) / 180;
}

export function radToDeg(rad: number): number {
  return (rad * 180) / Math.PI;
}
