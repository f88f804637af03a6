/** MCAP export of runs (Foxglove, ROS 2): pure, browser-safe. The Node file sink is ./node.ts. */
export * from './run-writer.js';
export * from './ros2-msgs.js';
export { TempBuffer } from '@mcap/core';
