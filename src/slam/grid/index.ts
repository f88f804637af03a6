/** Grid SLAM engine: see grid-slam.ts (its stages) and docs/grid-slam.md. */
export { GridSlam, type GridSlamInfo } from './grid-slam.js';
export { DEFAULT_GRID_SLAM_PARAMS, type GridSlamParams } from './params.js';
