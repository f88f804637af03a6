/** Scene files (rumbo-scene v1): parser/validator and serializer. Pure, no file access. */
export * from './errors.js';
export * from './parse.js';
