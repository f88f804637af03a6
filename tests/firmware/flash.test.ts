import { describe, expect, it } from 'vitest';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const arduino = fileURLToPath(new URL('../../arduino/', import.meta.url));
const sh = (args: string[], env: Record<string, string> = {}) => spawnSync('sh', args, { cwd: arduino, encoding: 'utf8', env: { ...process.env, ...env } });
const make = (args: string[]) => spawnSync('make', ['-s', '--no-print-directory', ...args], { cwd: arduino, encoding: 'utf8' });

describe('make -C arduino flash (bossac, without the IDE)', () => {
  it('refuses a missing PORT with one clear line, before building anything', () => {
    const r = make(['flash']);
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/^make flash: no PORT given: name the Due's native USB port, e\.g\. make -C arduino flash PORT=\/dev\/ttyACM0/m);
  });

  it('refuses a port that does not exist', () => {
    const r = make(['flash', 'PORT=/dev/ttyACM-rumbo-none']);
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/^make flash: \/dev\/ttyACM-rumbo-none does not exist: is the Due plugged in by its native USB port\?/m);
  });

  it('builds the IDE upload: the 1200-baud touch, then bossac erase/write/verify/boot/reset with long options Debian bossac 1.9 reads', () => {
    const dir = mkdtempSync(join(tmpdir(), 'rumbo-flash-'));
    const bin = join(dir, 'rumbo_due.bin');
    writeFileSync(bin, new Uint8Array(16));
    const r = sh(['tools/flash.sh', '/dev/ttyACM7', bin], { DRY_RUN: '1' });
    expect(r.status).toBe(0);
    expect(r.stdout.trim().split('\n')).toEqual([
      'stty -F /dev/ttyACM7 1200 hupcl',
      `bossac --port=/dev/ttyACM7 --usb-port=1 --erase --write --verify --boot=1 --reset ${bin}`,
    ]);
  });

  it('refuses a missing image', () => {
    const r = sh(['tools/flash.sh', '/dev/ttyACM7', '/nonexistent/rumbo_due.bin'], { DRY_RUN: '1' });
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/no firmware image at \/nonexistent\/rumbo_due\.bin \(make -C arduino sketch builds it\)/);
  });
});

describe('the .ino as the IDE compiles it (tools/ino-to-cpp.sh)', () => {
  it('puts Arduino.h first and a prototype for each top-level function before the first one, with #line', () => {
    const dir = mkdtempSync(join(tmpdir(), 'rumbo-ino-'));
    const ino = join(dir, 'demo.ino');
    writeFileSync(ino, ['#include "x.h"', 'int later(int a);', '', 'void setup() { later(1); }', '', 'static int later(int a) {', '  return a;', '}', 'void loop() {}', ''].join('\n'));
    const r = sh(['tools/ino-to-cpp.sh', ino]);
    expect(r.status).toBe(0);
    expect(r.stdout.split('\n')).toEqual([
      '#include <Arduino.h>',
      '#line 1 "demo.ino"',
      '#include "x.h"',
      'int later(int a);',
      '',
      '#line 4 "demo.ino"',
      'void setup();',
      '#line 6 "demo.ino"',
      'static int later(int a);',
      '#line 9 "demo.ino"',
      'void loop();',
      '#line 4 "demo.ino"',
      'void setup() { later(1); }',
      '',
      'static int later(int a) {',
      '  return a;',
      '}',
      'void loop() {}',
      '',
    ]);
  });
});
