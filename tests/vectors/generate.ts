/**
 * Writes tests/vectors/link.json, the byte vectors both codecs must reproduce: the
 * TypeScript one (tests/serial/link.test.ts) and the firmware's C++ one
 * (arduino/tests/test_link.cpp). One JSON object per line so the C++ side can read it
 * without a JSON library. Run: npx tsx tests/vectors/generate.ts
 */
import { writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { cobsEncode } from '../../src/serial/link/cobs.js';
import { crc16 } from '../../src/serial/link/crc16.js';
import { encodeFrame, rawFrame } from '../../src/serial/link/frame.js';
import { encodePayload, MsgType, messageFields, type LinkMessage } from '../../src/serial/link/messages.js';
import { encodeFrame as xv11Frame } from '../../src/serial/xv11/encoder.js';

const hex = (b: Uint8Array): string => Buffer.from(b).toString('hex');
const here = dirname(fileURLToPath(import.meta.url));

const lds = new Uint8Array(44);
xv11Frame(0, 300, [{ distanceMm: 1234 }, { distanceMm: NaN }, { distanceMm: 5000, strengthWarning: true }, { distanceMm: 150 }], lds, 0);
xv11Frame(1, 301.5, [{ distanceMm: 0x3fff }, { distanceMm: 256 }, { distanceMm: 255 }, { distanceMm: 1 }], lds, 22);

const messages: [string, number, LinkMessage][] = [
  ['hello', 0, { type: MsgType.HELLO, fwMajor: 1, fwMinor: 2, fwPatch: 3, protocol: 2, wheelRadiusUm: 35000, wheelBaseUm: 200000, stepsPerRev: 200, microsteps: 16, maxWheelSpeedMmS: 300, maxWheelAccelMmS2: 500, ldsTargetRpm: 300, stopDecelMmS2: 4000, uptimeMs: 4000000000, resetCause: 2 }],
  ['lds-two-frames', 1, { type: MsgType.LDS, deviceTimeUs: 123456789, frames: lds }],
  ['odom-negative', 258, { type: MsgType.ODOM, deviceTimeUs: 0xfffffff0, leftSteps: -123456, rightSteps: 2147483647 }],
  ['odom-zero', 0xffff, { type: MsgType.ODOM, deviceTimeUs: 0, leftSteps: 0, rightSteps: 0 }],
  ['status', 77, { type: MsgType.STATUS, deviceTimeUs: 5000000, ldsRpm64: 19200, ldsPwm: 180, watchdog: 2, ldsTargetRpm: 300, txDropped: 12, ldsChecksumErrors: 3, ldsSkippedBytes: 400, rxErrors: 1, staleDrives: 2, watchdogTrips: 1, setRefusals: 3, lastRefusal: 2, loopStalls: 65535 }],
  ['echo', 9, { type: MsgType.ECHO, token: 0xdeadbeef, deviceTimeUs: 42 }],
  ['drive', 10, { type: MsgType.DRIVE, driveSeq: 513, leftUmS: 300000, rightUmS: -150000, cmdAgeMs: 301 }],
  ['drive-zero', 11, { type: MsgType.DRIVE, driveSeq: 0, leftUmS: 0, rightUmS: 0, cmdAgeMs: 0 }],
  ['stop', 12, { type: MsgType.STOP }],
  ['heartbeat', 13, { type: MsgType.HEARTBEAT, token: 1 }],
  ['set', 14, { type: MsgType.SET, ldsTargetRpm: 270, maxWheelAccelMmS2: 800 }],
];

const lines: string[] = [];
lines.push(JSON.stringify({ name: 'crc-check', kind: 'crc', raw: hex(new TextEncoder().encode('123456789')), value: crc16(new TextEncoder().encode('123456789')) }));
// COBS edge cases (the examples of Cheshire & Baker / Wikipedia) and a full 254-byte block.
const cobsCases: [string, number[]][] = [
  ['cobs-zero', [0]],
  ['cobs-two-zeros', [0, 0]],
  ['cobs-mixed', [0x11, 0x22, 0x00, 0x33]],
  ['cobs-no-zero', [0x11, 0x22, 0x33, 0x44]],
  ['cobs-254', Array.from({ length: 254 }, (_, i) => i + 1)],
  ['cobs-255', Array.from({ length: 255 }, (_, i) => (i % 255) + 1)],
];
for (const [name, raw] of cobsCases) lines.push(JSON.stringify({ name, kind: 'cobs', raw: hex(Uint8Array.from(raw)), frame: hex(cobsEncode(Uint8Array.from(raw))) }));
for (const [name, seq, msg] of messages) {
  lines.push(JSON.stringify({ name, kind: 'msg', type: msg.type, seq, fields: messageFields(msg), payload: hex(encodePayload(msg)), frame: hex(encodeFrame(msg, seq)) }));
}
// Frames both decoders must reject (and count), each followed by a good STOP that must still decode.
const good = encodeFrame({ type: MsgType.STOP }, 99);
const badCrc = rawFrame(MsgType.STOP, 5, new Uint8Array(0));
badCrc[5]! ^= 0x01;
// Version 1: a device or host from before the v2 fields.
const badVersion = rawFrame(MsgType.STOP, 5, new Uint8Array(0), 1);
const badType = rawFrame(0x7f, 5, new Uint8Array(0));
const badLength = rawFrame(MsgType.HEARTBEAT, 5, new Uint8Array(3));
const rejects: [string, string, Uint8Array][] = [
  ['reject-crc', 'crc', Uint8Array.from([...cobsEncode(badCrc), 0])],
  ['reject-version', 'message', Uint8Array.from([...cobsEncode(badVersion), 0])],
  ['reject-type', 'message', Uint8Array.from([...cobsEncode(badType), 0])],
  ['reject-length', 'message', Uint8Array.from([...cobsEncode(badLength), 0])],
  ['reject-cobs', 'cobs', Uint8Array.from([0x05, 0x01, 0x02, 0x00])],
  // A code byte that points exactly one byte past the end of the frame (code 4, two data bytes).
  ['reject-cobs-overrun-by-one', 'cobs', Uint8Array.from([0x04, 0x01, 0x02, 0x00])],
  // The same one byte past the end of a second block.
  ['reject-cobs-second-block-overrun', 'cobs', Uint8Array.from([0x02, 0x07, 0x03, 0x01, 0x00])],
  ['reject-oversize', 'oversize', Uint8Array.from([...new Array(300).fill(0x42), 0])],
];
for (const [name, reason, bytes] of rejects) lines.push(JSON.stringify({ name, kind: 'reject', reason, frame: hex(Uint8Array.from([...bytes, ...good])) }));

writeFileSync(join(here, 'link.json'), '[\n' + lines.join(',\n') + '\n]\n');
process.stderr.write(`wrote ${lines.length} link vectors\n`);
