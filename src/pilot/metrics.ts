/**
 * What a mission has done so far, counted step by step for the Pilot: time, distance,
 * contacts, SLAM cost, safety and stuck interventions, errors against ground truth. The
 * Pilot puts a snapshot in every frame; the web app's panel and `rumbo sim` read them.
 * Frames: every pose here is in the MAP frame.
 */
import type { Point2, Pose2 } from '../core/pose.js';

export interface PilotMetrics {
  /** Seconds since the mission started (scan clock) [s]. */
  time: number;
  /** Steps (scans) so far. */
  steps: number;
  /** Wall contacts counted by the simulator (0 where there is no ground truth). */
  collisions: number;
  /** Distance travelled [m]: along the true trajectory when there is one, else the estimate's. */
  pathLengthM: number;
  /** Distance from the robot to the goal now [m], truth when known, else estimate. */
  goalDistanceM: number;
  /** Distance from the estimated pose to the goal [m]. */
  estGoalDistanceM: number;
  /** |estimate − truth| now [m], when there is ground truth. */
  poseErrorM?: number;
  /** |odometry − truth| now [m], when there is ground truth. */
  odometryErrorM?: number;
  /** Mean SLAM update time [ms]. */
  slamMsMean: number;
  /** Times the safety layer overrode the planner. */
  safetyInterventions: number;
  /** Times stuck detection asked for a replan. */
  stuckReplans: number;
}

/** The running counts behind PilotMetrics. */
export class MetricsCounter {
  private steps = 0;
  private slamMsTotal = 0;
  private pathLength = 0;
  private estPathLength = 0;
  private lastTruth: Pose2 | null = null;
  private lastEst: Pose2 | null = null;
  private collisions0: number | null = null;
  private contacts = 0;
  private interventions = 0;
  private replans = 0;

  /** One scan: SLAM's time [ms], the estimate, and the truth with the simulator's contact count when there is one. */
  addStep(slamMs: number, est: Pose2, truth?: { pose: Pose2; collisions: number }): void {
    this.steps++;
    this.slamMsTotal += slamMs;
    if (truth) {
      // Contacts before the mission started (a reused simulator) are not this mission's.
      this.collisions0 ??= truth.collisions;
      this.contacts = truth.collisions - this.collisions0;
      if (this.lastTruth) this.pathLength += Math.hypot(truth.pose.x - this.lastTruth.x, truth.pose.y - this.lastTruth.y);
      this.lastTruth = truth.pose;
    }
    if (this.lastEst) this.estPathLength += Math.hypot(est.x - this.lastEst.x, est.y - this.lastEst.y);
    this.lastEst = est;
  }

  addSafetyIntervention(): void {
    this.interventions++;
  }

  addStuckReplan(): void {
    this.replans++;
  }

  get stepCount(): number {
    return this.steps;
  }

  /** Wall contacts since the mission started. */
  get collisions(): number {
    return this.contacts;
  }

  /** The metrics now, for the robot at `est` (and `truth`, `odometry`) with `goal` (map frame). */
  snapshot(time: number, goal: Point2 | null, est: Pose2, odometry: Pose2, truth: Pose2 | undefined): PilotMetrics {
    const gdEst = goal ? Math.hypot(goal.x - est.x, goal.y - est.y) : Infinity;
    const m: PilotMetrics = {
      time,
      steps: this.steps,
      collisions: this.contacts,
      pathLengthM: truth ? this.pathLength : this.estPathLength,
      goalDistanceM: goal && truth ? Math.hypot(goal.x - truth.x, goal.y - truth.y) : gdEst,
      estGoalDistanceM: gdEst,
      slamMsMean: this.slamMsTotal / this.steps,
      safetyInterventions: this.interventions,
      stuckReplans: this.replans,
    };
    if (truth) {
      m.poseErrorM = Math.hypot(est.x - truth.x, est.y - truth.y);
      m.odometryErrorM = Math.hypot(odometry.x - truth.x, odometry.y - truth.y);
    }
    return m;
  }
}
