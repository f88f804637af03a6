/**
 * The scene model (DESIGN.md "File formats"): what a scene is, its defaults, the wall and
 * maze builders, the presets and the generated scenarios. Depends on src/core only; files
 * (parse, serialise, load) are src/io/scene's business.
 */
export * from './types.js';
export * from './defaults.js';
export * from './walls.js';
export * from './maze.js';
export * from './presets.js';
export * from './scenarios.js';
export * from './generate.js';
export * from './narrow.js';
