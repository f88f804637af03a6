import type { Pose2 } from '../../core/pose.js';
import type { Scene } from '../../scene/types.js';
import type { RunState } from '../run/run-state.js';
import type { View3D } from '../view3d/view3d.js';
import { byId } from './dom.js';

/**
 * The 2D / 3D tabs and the follow-robot box. three.js loads on the first visit to the 3D tab;
 * if it cannot start, the tab says why and the 2D view goes on.
 */
export class ViewTabs {
  private readonly view2d = byId('view2d');
  private readonly view3dPanel = byId('view3d');
  private readonly host3d = byId('view3d-host');
  private readonly follow = byId<HTMLInputElement>('follow');
  private view3d: View3D | null = null;
  private loading = false;

  /** `redraw` asks for the 2D canvas to be drawn again (it was hidden). */
  constructor(private readonly redraw: () => void) {
    const t2 = byId('tab-2d');
    const t3 = byId('tab-3d');
    const show = (three: boolean): void => {
      t2.setAttribute('aria-selected', String(!three));
      t3.setAttribute('aria-selected', String(three));
      // One tab stop for the list (the selected tab); arrows move between the tabs (ARIA tabs pattern).
      t2.tabIndex = three ? -1 : 0;
      t3.tabIndex = three ? 0 : -1;
      this.view2d.hidden = three;
      this.view3dPanel.hidden = !three;
      if (three) void this.ensure3d();
      this.view3d?.setActive(three);
      this.redraw();
    };
    t2.addEventListener('click', () => show(false));
    t3.addEventListener('click', () => show(true));
    for (const [tab, other] of [
      [t2, t3],
      [t3, t2],
    ] as const) {
      tab.addEventListener('keydown', (e) => {
        const to = e.key === 'ArrowLeft' || e.key === 'Home' ? t2 : e.key === 'ArrowRight' || e.key === 'End' ? t3 : e.key === 'ArrowUp' || e.key === 'ArrowDown' ? other : null;
        if (!to) return;
        e.preventDefault();
        to.focus();
        show(to === t3);
      });
    }
    this.follow.addEventListener('change', () => this.view3d?.setFollow(this.follow.checked));
  }

  /** Once per animation frame: the 3D view draws when it is shown and something changed. */
  update(scene: Scene, run: RunState, mapToWorld: Pose2): void {
    this.view3d?.update(scene, run, mapToWorld);
  }

  private async ensure3d(): Promise<void> {
    if (this.view3d || this.loading) return;
    this.loading = true;
    try {
      const mod = await import('../view3d/view3d.js');
      this.view3d = mod.createView3D(this.host3d);
      this.view3d.setFollow(this.follow.checked);
      this.view3d.setActive(!this.view3dPanel.hidden);
    } catch (e) {
      const p = document.createElement('p');
      p.className = 'no-webgl';
      p.textContent = `The 3D view could not start: ${(e as Error).message}. The 2D view works as before.`;
      this.host3d.replaceChildren(p);
    } finally {
      this.loading = false;
    }
  }
}
