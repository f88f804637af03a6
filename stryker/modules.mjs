/**
 * The modules under mutation testing (docs/testing.md): what each mutates and the tests
 * that run against it. Tests that spawn `bin/rumbo.js` are left out: a child process never
 * sees the active mutant, so they would only slow the run down.
 */
export const MODULES = {
  link: { mutate: ['src/serial/link/**/*.ts', '!src/serial/link/index.ts'], tests: ['tests/serial/**/*.test.ts'] },
  xv11: { mutate: ['src/serial/xv11/**/*.ts', '!src/serial/xv11/index.ts'], tests: ['tests/serial/**/*.test.ts'] },
  scene: { mutate: ['src/io/scene/**/*.ts', '!src/io/scene/index.ts'], tests: ['tests/io/scene/**/*.test.ts', 'tests/scene/**/*.test.ts', 'tests/ui/scene-doc.test.ts'] },
  carmen: { mutate: ['src/io/carmen/**/*.ts', '!src/io/carmen/index.ts'], tests: ['tests/io/carmen/**/*.test.ts', 'tests/eval/**/*.test.ts'] },
  planner: { mutate: ['src/planner/**/*.ts', '!src/planner/index.ts'], tests: ['tests/planner/**/*.test.ts'] },
  pilot: { mutate: ['src/pilot/**/*.ts'], tests: ['tests/pilot/**/*.test.ts'] },
  'grid-predict-match': { mutate: ['src/slam/grid/predict.ts', 'src/slam/grid/match.ts', 'src/slam/grid/scan-consistency.ts'], tests: ['tests/slam/grid/**/*.test.ts'] },
};
