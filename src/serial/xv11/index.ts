export * from './frame.js';
export * from './decoder.js';
export * from './revolution.js';
export { encodeFrame, encodeRevolution, sensorDegreeToAngle, type EncodeReading } from './encoder.js';
export * from './capture.js';
