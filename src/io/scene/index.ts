/** Scene files (rumbo-scene v1): types, parser/validator, serializer, presets. Pure, no file access. */
export * from './types.js';
export * from './parse.js';
export * from './presets.js';
export * from './maze.js';
