export * from './crc16.js';
export * from './cobs.js';
export * from './messages.js';
export * from './frame.js';
