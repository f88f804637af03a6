export * from './angle.js';
export * from './pose.js';
export * from './segment.js';
export * from './rng.js';
export * from './types.js';
export * from './params.js';
export * from './drive.js';
export * from './contracts.js';
