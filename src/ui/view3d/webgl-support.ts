/** Why WebGL is not available here, or null when it is. */
export function webglProblem(): string | null {
  try {
    const c = document.createElement('canvas');
    const gl = c.getContext('webgl2') ?? c.getContext('webgl');
    if (!gl) return 'this browser has no WebGL (it is turned off, or the graphics driver is blocked)';
    return null;
  } catch (e) {
    return `WebGL failed to start (${(e as Error).message})`;
  }
}
