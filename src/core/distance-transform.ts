/**
 * Exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012, "Distance
 * Transforms of Sampled Functions"): for every cell, the distance [cells] to the nearest
 * seed cell, by two passes of the 1-D lower-envelope-of-parabolas algorithm. O(width·height).
 * The planner's inflation (src/planner/inflation.ts) and the map importer (src/io/map) read it.
 */

const INF = 1e20;

/**
 * seeds[i] !== 0 marks an obstacle cell. Returns the distance of every cell to the nearest
 * obstacle cell centre, in cells (Float32Array, row-major like the input). With no seed at
 * all, every cell gets a large finite value (1e10).
 */
export function distanceTransform(seeds: Uint8Array, width: number, height: number): Float32Array {
  const n = width * height;
  const f = new Float64Array(n);
  for (let i = 0; i < n; i++) f[i] = seeds[i] ? 0 : INF;
  const maxDim = Math.max(width, height);
  const line = new Float64Array(maxDim);
  const out1 = new Float64Array(maxDim);
  const v = new Int32Array(maxDim);
  const z = new Float64Array(maxDim + 1);
  // Columns first, then rows, on squared distances.
  for (let x = 0; x < width; x++) {
    for (let y = 0; y < height; y++) line[y] = f[y * width + x]!;
    edt1d(line, height, out1, v, z);
    for (let y = 0; y < height; y++) f[y * width + x] = out1[y]!;
  }
  const out = new Float32Array(n);
  for (let y = 0; y < height; y++) {
    const row = y * width;
    for (let x = 0; x < width; x++) line[x] = f[row + x]!;
    edt1d(line, width, out1, v, z);
    for (let x = 0; x < width; x++) {
      const d2 = out1[x]!;
      out[row + x] = d2 >= INF / 2 ? 1e10 : Math.sqrt(d2);
    }
  }
  return out;
}

/** 1-D squared distance transform of f[0..n) into d, with scratch arrays v (int) and z. */
function edt1d(f: Float64Array, n: number, d: Float64Array, v: Int32Array, z: Float64Array): void {
  let k = 0;
  // Skip leading INF cells: parabolas of height INF never belong to the envelope.
  let first = 0;
  while (first < n && f[first]! >= INF) first++;
  if (first === n) {
    for (let q = 0; q < n; q++) d[q] = INF;
    return;
  }
  v[0] = first;
  z[0] = -INF;
  z[1] = INF;
  for (let q = first + 1; q < n; q++) {
    const fq = f[q]!;
    if (fq >= INF) continue;
    let p = v[k]!;
    let s = (fq + q * q - (f[p]! + p * p)) / (2 * q - 2 * p);
    // z[0] = −INF, so this never pops the last parabola.
    while (s <= z[k]!) {
      k--;
      p = v[k]!;
      s = (fq + q * q - (f[p]! + p * p)) / (2 * q - 2 * p);
    }
    k++;
    v[k] = q;
    z[k] = s;
    z[k + 1] = INF;
  }
  k = 0;
  for (let q = 0; q < n; q++) {
    while (z[k + 1]! < q) k++;
    const p = v[k]!;
    d[q] = (q - p) * (q - p) + f[p]!;
  }
}
