export type * from './types.js';
export { CarmenParseError, formatCarmenError, LASER_TIMING_PARAM, laserTimingOf, parseCarmenLine } from './parse.js';
export { formatCarmenRecord, writeCarmen } from './format.js';
export { CarmenStreamError, carmenLines, maybeGunzip, parseCarmenText, readCarmen, readCarmenEntries, type ByteSource, type CarmenEntry, type ReadCarmenOptions } from './reader.js';
export { DEFAULT_CARMEN_SCAN, isLaserRecord, laserGeometry, laserRecordToScan, type CarmenLaserRecord, type CarmenScanOptions } from './scan.js';
