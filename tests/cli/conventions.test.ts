import { describe, expect, it } from 'vitest';
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

const root = join(import.meta.dirname, '..', '..');
function rumbo(...args: string[]): { code: number; stdout: string; stderr: string } {
  const r = spawnSync(process.execPath, [join(root, 'bin', 'rumbo.js'), ...args], { cwd: root, encoding: 'utf8', timeout: 60_000 });
  return { code: r.status ?? -1, stdout: r.stdout, stderr: r.stderr };
}

describe('rumbo command-line conventions', () => {
  it('--version prints the package version', () => {
    const { version } = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8')) as { version: string };
    const r = rumbo('--version');
    expect(r.code).toBe(0);
    expect(r.stdout).toBe(`rumbo ${version}\n`);
  });

  it.each([[[]], [['log']], [['bench']], [['lds']], [['nope']], [['help', 'nope']], [['slam', '--bogus']]])('usage errors go to stderr with exit 2: rumbo %j', (args) => {
    const r = rumbo(...args);
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr).toMatch(/usage|unknown|missing|Unknown option/i);
    expect(r.stderr).not.toMatch(/\n\s+at /);
  });

  it.each(['sim', 'slam', 'eval', 'lds', 'log', 'bench'])("'rumbo help %s' and 'rumbo %s --help' print that command's usage", (cmd) => {
    const a = rumbo('help', cmd);
    const b = rumbo(cmd, '--help');
    expect(a.code).toBe(0);
    expect(b.code).toBe(0);
    expect(a.stdout).toMatch(new RegExp(`^usage: rumbo ${cmd}`));
    expect(b.stdout.startsWith(a.stdout.trimEnd().split('\n')[0]!)).toBe(true);
    expect(a.stdout).not.toMatch(/^commands:/m);
    // Every command that prints progress says how to silence it.
    if (['sim', 'slam', 'log', 'bench'].includes(cmd)) expect(a.stdout).toMatch(/--quiet/);
  });

  it('rumbo help sim documents every exit code', () => {
    const h = rumbo('help', 'sim').stdout;
    for (const s of ['0 reached', '3 unreachable', '4 timeout', '5 collision', '6 stopped', '2 bad input', '--allow']) expect(h).toContain(s);
  });

  it('rumbo sim exits 0 only for reached, unless --allow names the outcome', () => {
    const t = rumbo('sim', '--scene', 'seed-floor', '--slam', 'oracle', '--max-seconds', '2');
    expect(t.code).toBe(4);
    expect(JSON.parse(t.stdout).outcome).toBe('timeout');
    expect(t.stderr).toMatch(/timeout .*exit 4 \(--allow timeout to accept it\)/);
    expect(rumbo('sim', '--scene', 'seed-floor', '--slam', 'oracle', '--max-seconds', '2', '--allow', 'unreachable,timeout', '--quiet').code).toBe(0);
    const r = rumbo('sim', '--scene', 'seed-floor', '--slam', 'oracle', '--quiet');
    expect(r.code).toBe(0);
    expect(JSON.parse(r.stdout).outcome).toBe('reached');
    expect(r.stderr).toBe('');
    const bad = rumbo('sim', '--scene', 'seed-floor', '--allow', 'everything');
    expect(bad.code).toBe(2);
    expect(bad.stderr.trim()).toBe("rumbo sim: --allow: 'everything' is not one of reached, unreachable, timeout, collision, stopped, disconnected");
  });
});
