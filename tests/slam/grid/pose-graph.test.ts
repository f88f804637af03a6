import { describe, expect, it } from 'vitest';
import { between, type Pose2 } from '../../../src/core/pose.js';
import { Rng } from '../../../src/core/rng.js';
import { PoseGraph } from '../../../src/slam/grid/pose-graph.js';
import { BlockCholesky } from '../../../src/slam/grid/sparse-cholesky.js';
import { angleErr } from './helpers.js';

describe('block Cholesky of one pattern', () => {
  it('solves random sparse SPD block systems like dense elimination, system after system of one pattern, as each optimisation iteration does', () => {
    const rng = new Rng(3);
    const n = 9;
    const pairs: [number, number][] = [];
    for (let i = 1; i < n; i++) pairs.push([i, i - 1]);
    pairs.push([8, 0], [5, 1], [7, 3]);
    const chol = new BlockCholesky(n, pairs.map(([i, j]) => i * n + j));
    for (let round = 0; round < 3; round++) {
      // H = I + Σ JᵀJ over the pairs, with new numbers each round; off-diagonal blocks in the pattern's order.
      const dense = Array.from({ length: 3 * n }, (_, r) => Float64Array.from({ length: 3 * n }, (_, c) => (r === c ? 1 : 0)));
      for (const [a, b] of pairs) {
        const J = Array.from({ length: 3 }, () => Array.from({ length: 6 }, () => rng.gaussian()));
        const idx = [3 * a, 3 * a + 1, 3 * a + 2, 3 * b, 3 * b + 1, 3 * b + 2];
        for (let r = 0; r < 6; r++) for (let c = 0; c < 6; c++) dense[idx[r]!]![idx[c]!]! += J.reduce((s, row) => s + row[r]! * row[c]!, 0);
      }
      const diag = new Float64Array(9 * n);
      for (let i = 0; i < n; i++) for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) diag[9 * i + 3 * r + c] = dense[3 * i + r]![3 * i + c]!;
      const off = new Float64Array(9 * pairs.length);
      pairs.forEach(([i, j], t) => {
        for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) off[9 * t + 3 * r + c] = dense[3 * i + r]![3 * j + c]!;
      });
      const b = Float64Array.from({ length: 3 * n }, () => rng.gaussian());
      const x = chol.solve(diag, off, b)!;
      expect(x, `round ${round}`).not.toBeNull();
      for (let r = 0; r < 3 * n; r++) {
        let s = 0;
        for (let c = 0; c < 3 * n; c++) s += dense[r]![c]! * x[c]!;
        expect(s, `round ${round}, row ${r}`).toBeCloseTo(b[r]!, 9);
      }
    }
  });
});

describe('SE(2) pose graph', () => {
  const truth: Pose2[] = [
    { x: 0, y: 0, theta: 0 },
    { x: 2, y: 0, theta: Math.PI / 2 },
    { x: 2, y: 1.5, theta: Math.PI },
    { x: 0.5, y: 1.5, theta: -Math.PI / 2 },
    { x: 0.4, y: 0.2, theta: -0.1 },
  ];

  it('solves a known small graph exactly from a bad initial guess', () => {
    const g = new PoseGraph();
    const rng = new Rng(5);
    for (const p of truth) g.addNode({ x: p.x + rng.gaussian(0, 0.3), y: p.y + rng.gaussian(0, 0.3), theta: p.theta + rng.gaussian(0, 0.2) });
    g.poses[0] = { ...truth[0]! };
    const pairs: [number, number][] = [[0, 1], [1, 2], [2, 3], [3, 4], [4, 0], [1, 3]];
    for (const [a, b] of pairs) {
      g.addEdge({ from: a, to: b, z: between(truth[a]!, truth[b]!), infoXY: 400, infoTheta: 1000, huber: 0, kind: a < b ? 'odom' : 'loop' });
    }
    g.optimize(20);
    for (let i = 0; i < truth.length; i++) {
      expect(g.poses[i]!.x).toBeCloseTo(truth[i]!.x, 6);
      expect(g.poses[i]!.y).toBeCloseTo(truth[i]!.y, 6);
      expect(angleErr(g.poses[i]!.theta, truth[i]!.theta)).toBeLessThan(1e-6);
    }
    expect(g.cost()).toBeLessThan(1e-10);
  });

  it('with a Huber kernel, one wrong loop edge bends the graph far less than plain least squares', () => {
    const run = (huber: number): number => {
      const g = new PoseGraph();
      for (const p of truth) g.addNode(p);
      for (let i = 0; i + 1 < truth.length; i++)
        g.addEdge({ from: i, to: i + 1, z: between(truth[i]!, truth[i + 1]!), infoXY: 400, infoTheta: 1000, huber: 0, kind: 'odom' });
      // Correct closure and a wrong one claiming node 4 sits 1 m away.
      g.addEdge({ from: 0, to: 3, z: between(truth[0]!, truth[3]!), infoXY: 400, infoTheta: 1000, huber, kind: 'loop' });
      const wrong = between(truth[0]!, truth[4]!);
      g.addEdge({ from: 0, to: 4, z: { ...wrong, x: wrong.x + 1 }, infoXY: 400, infoTheta: 1000, huber, kind: 'loop' });
      g.optimize(30);
      return Math.max(...truth.map((t, i) => Math.hypot(g.poses[i]!.x - t.x, g.poses[i]!.y - t.y)));
    };
    const plain = run(0);
    const robust = run(3);
    expect(plain).toBeGreaterThan(0.2);
    expect(robust).toBeLessThan(0.6 * plain);
  });
});
