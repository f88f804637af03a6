import { expect, openApp, test } from './fixtures.js';
import type { Page } from '@playwright/test';

/** What the robot UI exposes for tests (src/ui/robot/robot-ui.ts). */
type RobotWindow = Window & {
  __rumboRobotUi: {
    linkState: string;
    virtualPort: {
      unplug(): void;
      openedAt: number[];
      device: {
        watchdog: number;
        wheelSpeeds: { left: number; right: number };
        counters: { watchdogTrips: number };
        lastTripAt: number | null;
        wheelsStoppedAt: number | null;
        lastHostAt: number;
        deviceTime: number;
        sim: { truePose: { x: number; y: number }; collisions: number; scene: { goal: { x: number; y: number } } };
        /** The firmware in WebAssembly on its virtual board (src/serial/firmware). */
        board: { pulseViolations: number; motorPositions: { left: number; right: number }; stepCounts: { left: number; right: number } };
      };
    } | null;
  };
};

async function loadSeedFloor(page: Page): Promise<void> {
  await page.getByLabel('Preset').selectOption('seed-floor');
  await page.getByRole('button', { name: 'Load preset' }).click();
}

async function connectVirtual(page: Page): Promise<void> {
  await page.getByRole('button', { name: 'Robot', exact: true }).click();
  const dialog = page.getByRole('dialog', { name: 'Robot link' });
  await expect(dialog).toBeVisible();
  await dialog.getByRole('button', { name: 'Virtual robot' }).click();
  await expect(page.getByRole('button', { name: 'Robot: Virtual robot' })).toBeVisible();
  // The telemetry panel fills from the real byte stream: the LDS spins at ~300 rpm.
  const panel = page.getByRole('region', { name: 'Robot telemetry' });
  await expect(panel).toBeVisible();
  await expect(panel.getByLabel('LDS speed')).toHaveText(/^(29\d|30\d)\.\d rpm$/, { timeout: 10_000 });
}

test('the app maps seed-floor and reaches the goal driving the virtual Due through the serial path', async ({ page }) => {
  test.setTimeout(240_000);
  await openApp(page);
  await loadSeedFloor(page);
  await connectVirtual(page);
  await page.getByRole('button', { name: 'Play' }).click();
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText('Goal reached', { timeout: 200_000 });
  const panel = page.getByRole('region', { name: 'Robot telemetry' });
  await expect(panel.getByLabel('Link frame errors')).toHaveText(/^0\.00 % \(0\)$/);
  await expect(panel.getByLabel('Latency')).toHaveText(/ms$/);
  // The virtual device's true pose is at the goal and it never touched a wall. (Its watchdog
  // may have fired if this loaded machine stalled the page for > 200 ms: that is the
  // watchdog doing its job, and the next DRIVE resumes.)
  const dev = await page.evaluate(() => {
    const d = (window as unknown as RobotWindow).__rumboRobotUi.virtualPort!.device;
    const b = d.board;
    return {
      pose: d.sim.truePose,
      goal: d.sim.scene.goal,
      collisions: d.sim.collisions,
      opened: (window as unknown as RobotWindow).__rumboRobotUi.virtualPort!.openedAt,
      violations: b.pulseViolations,
      motors: b.motorPositions,
      counted: b.stepCounts,
    };
  });
  expect(Math.hypot(dev.pose.x - dev.goal.x, dev.pose.y - dev.goal.y)).toBeLessThan(0.35);
  expect(dev.collisions).toBe(0);
  expect(dev.opened).toEqual([115200]);
  // The wheels turned by the firmware's step pulses: what the emulated DRV8825s counted on
  // the STEP/DIR pins is what the firmware reported in ODOM, with no timing breach.
  expect(Math.abs(dev.motors.left) + Math.abs(dev.motors.right)).toBeGreaterThan(10_000);
  expect(dev.motors).toEqual(dev.counted);
  expect(dev.violations).toBe(0);
});

test('unplugging mid-run pauses the Pilot with a message and the device watchdog stops the wheels', async ({ page }) => {
  test.setTimeout(120_000);
  await openApp(page);
  await loadSeedFloor(page);
  await connectVirtual(page);
  await page.getByRole('button', { name: 'Play' }).click();
  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText('Running');
  // Wait until the robot is actually moving.
  await page.waitForFunction(() => {
    const w = (window as unknown as RobotWindow).__rumboRobotUi.virtualPort!.device.wheelSpeeds;
    return Math.abs(w.left) + Math.abs(w.right) > 0.1;
  }, undefined, { timeout: 30_000 });
  const before = await page.evaluate(() => (window as unknown as RobotWindow).__rumboRobotUi.virtualPort!.device.deviceTime);
  await page.evaluate(() => (window as unknown as RobotWindow).__rumboRobotUi.virtualPort!.unplug());

  await expect(page.getByRole('status', { name: 'Outcome' })).toHaveText(/Robot disconnected: .*unplugged/);
  await expect(page.getByRole('alert').filter({ hasText: /disconnected/ }).first()).toBeVisible();
  await expect(page.getByRole('button', { name: 'Robot: disconnected' })).toBeVisible();
  const panel = page.getByRole('region', { name: 'Robot telemetry' });
  await expect(panel.getByLabel('Device watchdog')).toHaveText('tripped: wheels stopped', { timeout: 5_000 });
  const dev = await page.evaluate(() => {
    const d = (window as unknown as RobotWindow).__rumboRobotUi.virtualPort!.device;
    return { watchdog: d.watchdog, wheels: d.wheelSpeeds, trips: d.counters.watchdogTrips, trippedAt: d.lastTripAt, stoppedAt: d.wheelsStoppedAt, lastHost: d.lastHostAt };
  });
  expect(dev.watchdog).toBe(2);
  expect(dev.wheels).toEqual({ left: 0, right: 0 });
  expect(dev.trips).toBeGreaterThanOrEqual(1);
  // The host was heard until the unplug; the watchdog fired after it and the wheels were at
  // rest within 300 ms of the last DRIVE/HEARTBEAT (device clock, 10 ms ticks).
  expect(dev.lastHost).toBeGreaterThan(before - 0.2);
  expect(dev.trippedAt!).toBeGreaterThan(before);
  expect(dev.stoppedAt! - dev.lastHost).toBeLessThanOrEqual(0.3);

  // Back to the simulator from the dialog.
  await page.getByRole('button', { name: 'Robot: disconnected' }).click();
  await page.getByRole('dialog', { name: 'Robot link' }).getByRole('button', { name: 'Back to simulator' }).click();
  await expect(page.getByRole('button', { name: 'Robot', exact: true })).toBeVisible();
});

test('without WebSerial the dialog names the browsers that have it and still offers the virtual robot', async ({ page }) => {
  await page.addInitScript(() => {
    Object.defineProperty(Navigator.prototype, 'serial', { get: () => undefined, configurable: true });
  });
  await openApp(page);
  await page.getByRole('button', { name: 'Robot', exact: true }).click();
  const dialog = page.getByRole('dialog', { name: 'Robot link' });
  await expect(dialog.getByRole('note')).toHaveText(/Chrome, Edge and Opera on desktop/);
  await expect(dialog.getByRole('button', { name: 'Connect Due (USB)' })).toBeDisabled();
  await expect(dialog.getByRole('button', { name: 'Virtual robot' })).toBeEnabled();
});

test('with ?fakeserial=1 "Connect Due (USB)" picks the Due through navigator.serial, never at 1200 baud, and disconnects cleanly', async ({ page }) => {
  await page.goto('/?fakeserial=1');
  await page.waitForFunction(() => (window as unknown as { rumbo?: unknown }).rumbo !== undefined);
  await page.getByRole('button', { name: 'Robot', exact: true }).click();
  await page.getByRole('dialog', { name: 'Robot link' }).getByRole('button', { name: 'Connect Due (USB)' }).click();
  await expect(page.getByRole('button', { name: 'Robot: Due (USB)' })).toBeVisible();
  const panel = page.getByRole('region', { name: 'Robot telemetry' });
  await expect(panel.getByLabel('LDS speed')).toHaveText(/rpm$/, { timeout: 10_000 });
  await expect(panel.getByLabel('Firmware')).toHaveText(/^1\.1\.0 \(protocol 2\)$/);
  await page.getByRole('button', { name: 'Robot: Due (USB)' }).click();
  await page.getByRole('dialog', { name: 'Robot link' }).getByRole('button', { name: 'Disconnect' }).click();
  await expect(page.getByRole('button', { name: 'Robot', exact: true })).toBeVisible();
  const bauds = await page.evaluate(() => {
    const f = (window as unknown as { __rumboFakeSerial: { ports: { openedAt: number[] }[] } }).__rumboFakeSerial;
    return f.ports.flatMap((p) => p.openedAt);
  });
  expect(bauds).toEqual([115200]);
  // Granted once: the next connect reuses the port without a picker (getPorts()).
  const granted = await page.evaluate(async () => (await (navigator as unknown as { serial: { getPorts(): Promise<unknown[]> } }).serial.getPorts()).length);
  expect(granted).toBe(1);
});
