export * from './clustering.js';
export * from './iepf.js';
export * from './tls.js';
export * from './extract.js';
