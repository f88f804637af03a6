/**
 * A goal the map shows blocked (an obstacle on it or within the robot's radius of it): the
 * robot goes as near as the map lets it and waits there, looking, for up to `confirm` seconds
 * before the goal is unreachable. A map error near the goal often disappears when SLAM closes
 * a loop, or when the robot sees the goal's surroundings from close by. The wait only counts
 * once the robot is next to the goal: from afar the map near it is coarse.
 */
import type { Point2 } from '../core/pose.js';
import type { PlannerInput } from '../core/contracts.js';
import type { CostMap } from './inflation.js';
import type { Tier, TierResult } from './grid-tiers.js';
import type { Pinch } from './passages.js';

export type JudgedPlan =
  | { ok: true; path: Point2[]; costMap: CostMap; tier: Tier; pinch?: Pinch; lengthM: number }
  /** confirm: how much longer [s] "no path" must last before it is final. */
  | { ok: false; reason: string; goalBlocked: boolean; confirm: number | null };

/** The robot counts as next to a blocked goal within approachRadius plus this [m] (pure pursuit stops short). */
const NEAR_GOAL_SLACK = 0.2;

export class GoalWait {
  /** The current path ends near, not at, a goal the map shows blocked. */
  approaching = false;
  /** Why the goal looks blocked. */
  reason = '';
  /** When the robot, next to the blocked goal, began to wait [s]. */
  since: number | null = null;

  constructor(
    readonly confirm: number,
    private readonly approachRadius: number,
  ) {}

  reset(): void {
    this.approaching = false;
    this.since = null;
  }

  /** The plan to follow given the searches' result `r`, or why there is none; `near` searches to any open cell near the goal. */
  judge(r: TierResult, input: PlannerInput, near: () => TierResult): JudgedPlan {
    const t = input.time;
    this.approaching = false;
    const nearGoal = Math.hypot(input.goal.x - input.pose.x, input.goal.y - input.pose.y) <= this.approachRadius + NEAR_GOAL_SLACK;
    if (!r.ok && r.result.code === 'goal-blocked') {
      this.reason = r.result.reason;
      const n = near();
      if (n.ok) {
        this.approaching = true;
        this.track(nearGoal, t);
        if (this.since === null || t - this.since < this.confirm) return accept(n);
      } else this.since ??= t;
      return { ok: false, reason: r.result.reason, goalBlocked: true, confirm: Math.max(0, this.confirm - (t - (this.since ?? t))) };
    }
    if (r.ok && r.result.goalMovedM > 0) {
      // The goal's own cell is blocked but a cell next to it is open: go there, and if the
      // goal is still blocked when the robot arrives, it is the same wait as above.
      this.approaching = true;
      const g = input.goal;
      this.reason = `the goal (${g.x.toFixed(2)}, ${g.y.toFixed(2)}) is closer than ${r.result.costMap.options.blockedRadius.toFixed(2)} m to an obstacle on the map`;
      this.track(nearGoal, t);
      if (this.since !== null && t - this.since >= this.confirm) return { ok: false, reason: this.reason, goalBlocked: true, confirm: 0 };
      return accept(r);
    }
    this.since = null;
    return r.ok ? accept(r) : { ok: false, reason: r.result.reason, goalBlocked: false, confirm: null };
  }

  private track(nearGoal: boolean, t: number): void {
    if (nearGoal) this.since ??= t;
    else this.since = null;
  }
}

function accept(r: Extract<TierResult, { ok: true }>): JudgedPlan {
  let L = 0;
  for (let k = 1; k < r.path.length; k++) L += Math.hypot(r.path[k]!.x - r.path[k - 1]!.x, r.path[k]!.y - r.path[k - 1]!.y);
  return { ok: true, path: r.path, costMap: r.result.costMap, tier: r.tier, ...(r.pinch ? { pinch: r.pinch } : {}), lengthM: L };
}
