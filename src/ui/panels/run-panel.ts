import type { Scene } from '../../scene/types.js';
import type { RunSettings } from '../run/protocol.js';
import { byId, setText } from './dom.js';

type LidarModel = Scene['noise']['lidar']['model'];
type OdometryModel = Scene['noise']['odometry']['model'];

/** What the Run panel asks of the app. */
export interface RunPanelActions {
  playPause(): void;
  step(): void;
  reset(): void;
  /** Simulated seconds per wall second, 0 = as fast as possible. */
  setSpeed(speed: number): void;
  setSeed(seed: number): void;
  setSettings(s: Partial<RunSettings>): void;
  setNoise(noise: { lidar?: LidarModel; odometry?: OdometryModel }): void;
  notify(message: string, level: 'error'): void;
}

/** The largest seed: the scene's RNG takes a 32-bit unsigned seed. */
export const MAX_SEED = 0xffffffff;

/** A typed seed, or why it is not one. */
export function parseSeed(text: string): { ok: true; seed: number } | { ok: false; message: string } {
  const v = Number(text);
  if (!Number.isInteger(v) || v < 0 || v > MAX_SEED) return { ok: false, message: `Seed must be a whole number from 0 to ${MAX_SEED}, not '${text}'` };
  return { ok: true, seed: v };
}

/** Play / step / reset, the speed, the seed, the SLAM engine, the planner and the noise models. */
export class RunPanel {
  private readonly play = byId<HTMLButtonElement>('play');
  private readonly seed = byId<HTMLInputElement>('seed');
  private readonly slam = byId<HTMLSelectElement>('slam');
  private readonly planner = byId<HTMLSelectElement>('planner');
  private readonly lidarNoise = byId<HTMLSelectElement>('lidar-noise');
  private readonly odomNoise = byId<HTMLSelectElement>('odom-noise');
  private readonly speeds = [...document.querySelectorAll<HTMLInputElement>('input[name=speed]')];
  /** The scene's seed as last shown: a rejected entry goes back to it. */
  private shownSeed = 0;

  constructor(actions: RunPanelActions) {
    this.play.addEventListener('click', () => actions.playPause());
    byId('step').addEventListener('click', () => actions.step());
    byId('reset').addEventListener('click', () => actions.reset());
    for (const r of this.speeds) {
      r.addEventListener('change', () => {
        if (r.checked) actions.setSpeed(Number(r.value));
      });
    }
    this.seed.addEventListener('change', () => {
      const r = parseSeed(this.seed.value);
      if (r.ok) return actions.setSeed(r.seed);
      actions.notify(r.message, 'error');
      this.seed.value = String(this.shownSeed);
    });
    this.slam.addEventListener('change', () => actions.setSettings({ slam: this.slam.value as RunSettings['slam'] }));
    this.planner.addEventListener('change', () => actions.setSettings({ planner: this.planner.value as RunSettings['planner'] }));
    this.lidarNoise.addEventListener('change', () => actions.setNoise({ lidar: this.lidarNoise.value as LidarModel }));
    this.odomNoise.addEventListener('change', () => actions.setNoise({ odometry: this.odomNoise.value as OdometryModel }));
  }

  /** Puts the scene's seed and noise models and the run settings into the inputs. */
  showScene(scene: Scene, settings: RunSettings): void {
    this.shownSeed = scene.seed;
    if (Number(this.seed.value) !== scene.seed) this.seed.value = String(scene.seed);
    this.lidarNoise.value = scene.noise.lidar.model;
    this.odomNoise.value = scene.noise.odometry.model;
    this.slam.value = settings.slam;
    this.planner.value = settings.planner;
  }

  showRunning(on: boolean): void {
    setText(this.play, on ? 'Pause' : 'Play');
    this.play.setAttribute('aria-pressed', String(on));
  }

  showSpeed(speed: number): void {
    for (const r of this.speeds) if (Number(r.value) === speed) r.checked = true;
  }
}
