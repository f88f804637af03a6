/**
 * A run (a simulated mission, a replayed log, later an app session) as an MCAP file that
 * Foxglove opens: ROS 2 messages (`ros2msg` schemas, CDR payloads) on the topics a ROS
 * robot would publish. Fed with plain data, one step per scan; no Node or DOM API, so the
 * browser can write into memory (TempBuffer) and the CLI into a file (./node.ts).
 *
 * Topics (frames follow REP-105: map → odom → base_link → laser):
 *   /scan               sensor_msgs/LaserScan   frame laser (= base_link: rumbo scans are in the robot frame)
 *   /odom               nav_msgs/Odometry       odom → base_link, twist from consecutive odometry poses
 *   /tf                 tf2_msgs/TFMessage      map → odom (SLAM correction), odom → base_link
 *   /tf_static          tf2_msgs/TFMessage      base_link → laser, once
 *   /map                nav_msgs/OccupancyGrid  the SLAM map as it grows: at most once a second, and
 *                       less often for a big map (gridBytesPerS)
 *   /plan               nav_msgs/Path           the planned path (map frame), when there is one
 *   /slam/pose          geometry_msgs/PoseStamped  the SLAM estimate (map frame)
 *   /ground_truth/pose  geometry_msgs/PoseStamped  the true pose (map frame), when known
 *   /goal               geometry_msgs/PoseStamped  the goal, when set or changed
 * Log times are the scan stamps, never decreasing (a stamp that steps back is written at
 * the previous time; its header keeps the real stamp).
 */
import { McapWriter, type IWritable } from '@mcap/core';
import { compose, inverse, type Point2, type Pose2 } from '../../core/pose.js';
import { beamTime, type OccupancyGrid, type Scan } from '../../core/types.js';
import { ros2SchemaName, ros2SchemaText, ros2Writer, type Ros2Type } from './ros2-msgs.js';

export const MCAP_TOPICS = {
  scan: { topic: '/scan', type: 'sensor_msgs/LaserScan' },
  odom: { topic: '/odom', type: 'nav_msgs/Odometry' },
  tf: { topic: '/tf', type: 'tf2_msgs/TFMessage' },
  tfStatic: { topic: '/tf_static', type: 'tf2_msgs/TFMessage' },
  map: { topic: '/map', type: 'nav_msgs/OccupancyGrid' },
  plan: { topic: '/plan', type: 'nav_msgs/Path' },
  pose: { topic: '/slam/pose', type: 'geometry_msgs/PoseStamped' },
  truth: { topic: '/ground_truth/pose', type: 'geometry_msgs/PoseStamped' },
  goal: { topic: '/goal', type: 'geometry_msgs/PoseStamped' },
} as const satisfies Record<string, { topic: string; type: Ros2Type }>;

export type McapTopicKey = keyof typeof MCAP_TOPICS;

export const FRAMES = { map: 'map', odom: 'odom', base: 'base_link', laser: 'laser' } as const;

/** One step of a run: what the Pilot's frame (or a SLAM update over a log) says. */
export interface RunStep {
  /** Scan stamp [s]. */
  stamp: number;
  scan: Scan;
  /** Odometry pose in the odom frame. */
  odometry: Pose2;
  /** SLAM estimate in the map frame. */
  pose: Pose2;
  /** True pose in the map frame, when known. */
  truth?: Pose2;
  /** Planned path in the map frame. */
  path?: readonly Point2[];
  /** Goal in the map frame. */
  goal?: Point2 | null;
}

/**
 * The RunStep of a Pilot frame (src/pilot/frame.ts: map-frame pose, odometry, truth, path,
 * goal), typed structurally so this module needs nothing from the Pilot.
 */
export function stepOfFrame(f: { scan: Scan; odometry: Pose2; pose: Pose2; truth?: Pose2; path?: readonly Point2[]; goal: Point2 | null }): RunStep {
  return {
    stamp: f.scan.stamp,
    scan: f.scan,
    odometry: f.odometry,
    pose: f.pose,
    ...(f.truth ? { truth: f.truth } : {}),
    ...(f.path ? { path: f.path } : {}),
    goal: f.goal,
  };
}

/** What a SlamMap offers; grid() is only called when a /map message is due. */
export interface GridSource {
  readonly version: number;
  grid(): OccupancyGrid;
}

export interface RunMcapOptions {
  /** Minimum time between two /map messages [s] (default 1: the map changes slowly, grids are big). */
  gridPeriodS?: number;
  /**
   * Map bytes per second of run time at most (default 64 kB/s): a large map is sent less
   * often, so an hour-long log of a big building stays a file of tens of MB, not gigabytes.
   */
  gridBytesPerS?: number;
  /** Free text stored in the file's `rumbo` metadata record (scene, seed, engine…). */
  metadata?: Record<string, string>;
  /** Chunk size [bytes] before the writer starts a new chunk (default 1 MiB). */
  chunkSize?: number;
}

interface Time {
  sec: number;
  nanosec: number;
}

function rosTime(stamp: number): Time {
  const t = Math.max(0, stamp);
  let sec = Math.floor(t);
  let nanosec = Math.round((t - sec) * 1e9);
  if (nanosec >= 1e9) {
    sec += 1;
    nanosec -= 1e9;
  }
  return { sec, nanosec };
}

function nanos(t: Time): bigint {
  return BigInt(t.sec) * 1_000_000_000n + BigInt(t.nanosec);
}

function quat(theta: number): { x: number; y: number; z: number; w: number } {
  return { x: 0, y: 0, z: Math.sin(theta / 2), w: Math.cos(theta / 2) };
}

function rosPose(p: Pose2): { position: { x: number; y: number; z: number }; orientation: ReturnType<typeof quat> } {
  return { position: { x: p.x, y: p.y, z: 0 }, orientation: quat(p.theta) };
}

function transform(stamp: Time, parent: string, child: string, p: Pose2): unknown {
  return {
    header: { stamp, frame_id: parent },
    child_frame_id: child,
    transform: { translation: { x: p.x, y: p.y, z: 0 }, rotation: quat(p.theta) },
  };
}

const ZERO_COV = new Float64Array(36);

/** rosbag2's QoS text for a latched (transient local, keep last 1, reliable) topic. */
const LATCHED_QOS = [
  '- history: 1',
  '  depth: 1',
  '  reliability: 1',
  '  durability: 1',
  '  deadline:\n    sec: 2147483647\n    nsec: 4294967295',
  '  lifespan:\n    sec: 2147483647\n    nsec: 4294967295',
  '  liveliness: 1',
  '  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295',
  '  avoid_ros_namespace_conventions: false',
  '',
].join('\n');

export class RunMcapWriter {
  /** Messages written per topic key. */
  readonly counts: Record<McapTopicKey, number> = { scan: 0, odom: 0, tf: 0, tfStatic: 0, map: 0, plan: 0, pose: 0, truth: 0, goal: 0 };
  private readonly channels = new Map<McapTopicKey, number>();
  private readonly writers = new Map<Ros2Type, ReturnType<typeof ros2Writer>>();
  private readonly sequences = new Map<McapTopicKey, number>();
  private lastLog = 0n;
  private lastGridStamp = -Infinity;
  private lastGridVersion = -1;
  private lastGridBytes = 0;
  private lastOdom: { stamp: number; pose: Pose2 } | null = null;
  private lastGoal: string | null = null;
  private started = false;
  private closed = false;
  private queue: Promise<void> = Promise.resolve();
  private readonly gridPeriodS: number;
  private readonly gridBytesPerS: number;

  private constructor(
    private readonly mcap: McapWriter,
    private readonly o: RunMcapOptions,
  ) {
    this.gridPeriodS = o.gridPeriodS ?? 1;
    this.gridBytesPerS = o.gridBytesPerS ?? 64_000;
  }

  /** Starts the file on `sink` (any IWritable: a TempBuffer in memory, a file in Node). */
  static async create(sink: IWritable, o: RunMcapOptions = {}): Promise<RunMcapWriter> {
    const mcap = new McapWriter({ writable: sink, chunkSize: o.chunkSize ?? 1 << 20 });
    const w = new RunMcapWriter(mcap, o);
    await w.start();
    return w;
  }

  private async start(): Promise<void> {
    // profile 'ros2' tells readers the channels carry ROS 2 messages (MCAP well-known profiles).
    await this.mcap.start({ profile: 'ros2', library: 'rumbo' });
    const schemaIds = new Map<Ros2Type, number>();
    for (const [key, { topic, type }] of Object.entries(MCAP_TOPICS) as [McapTopicKey, (typeof MCAP_TOPICS)[McapTopicKey]][]) {
      let schemaId = schemaIds.get(type);
      if (schemaId === undefined) {
        schemaId = await this.mcap.registerSchema({ name: ros2SchemaName(type), encoding: 'ros2msg', data: new TextEncoder().encode(ros2SchemaText(type)) });
        schemaIds.set(type, schemaId);
        this.writers.set(type, ros2Writer(type));
      }
      const metadata = new Map<string, string>();
      // `ros2 bag play` re-publishes /tf_static and /map latched (transient local) only with this QoS.
      if (key === 'tfStatic' || key === 'map') metadata.set('offered_qos_profiles', LATCHED_QOS);
      this.channels.set(key, await this.mcap.registerChannel({ topic, messageEncoding: 'cdr', schemaId, metadata }));
    }
    if (this.o.metadata && Object.keys(this.o.metadata).length > 0) {
      await this.mcap.addMetadata({ name: 'rumbo', metadata: new Map(Object.entries(this.o.metadata)) });
    }
  }

  /**
   * Encodes now (so the message shows the data as it is at this call) and queues the write:
   * McapWriter takes one call at a time, and callers such as a Pilot's frame hook cannot wait.
   */
  private emit(key: McapTopicKey, stamp: Time, message: unknown): void {
    const type = MCAP_TOPICS[key].type;
    const data = this.writers.get(type)!.writeMessage(message);
    let t = nanos(stamp);
    if (t < this.lastLog) t = this.lastLog;
    this.lastLog = t;
    const sequence = this.sequences.get(key) ?? 0;
    this.sequences.set(key, sequence + 1);
    this.counts[key]++;
    const channelId = this.channels.get(key)!;
    this.queue = this.queue.then(() => this.mcap.addMessage({ channelId, sequence, logTime: t, publishTime: t, data }));
    // A failed write surfaces at close() (or to whoever awaits step()), not as an unhandled rejection.
    this.queue.catch(() => undefined);
  }

  /**
   * Writes one step. Everything is encoded before this returns (`map.grid()` is read only
   * when a /map message is due and the map changed); the returned promise settles when the
   * step is in the sink. Callers may skip awaiting it: writes keep their order.
   */
  step(s: RunStep, map?: GridSource): Promise<void> {
    if (this.closed) throw new Error('RunMcapWriter: step after close');
    const stamp = rosTime(s.stamp);
    if (!this.started) {
      this.started = true;
      this.emit('tfStatic', stamp, { transforms: [transform(stamp, FRAMES.base, FRAMES.laser, { x: 0, y: 0, theta: 0 })] });
    }
    const sc = s.scan;
    const n = sc.ranges.length;
    const ranges = new Float32Array(n);
    // REP-117: +Inf = nothing within range; rumbo's NaN means no return.
    for (let i = 0; i < n; i++) ranges[i] = Number.isNaN(sc.ranges[i]!) ? Infinity : sc.ranges[i]!;
    // LaserScan's header stamp is the time of beam 0 (ROS); rumbo's stamp is the last beam's.
    // The message is logged at rumbo's stamp, when the whole revolution was in.
    this.emit('scan', stamp, {
      header: { stamp: rosTime(beamTime(sc, 0)), frame_id: FRAMES.laser },
      angle_min: sc.angleMin,
      angle_max: sc.angleMin + (n - 1) * sc.angleIncrement,
      angle_increment: sc.angleIncrement,
      time_increment: sc.timeIncrement ?? 0,
      scan_time: sc.scanTime ?? 0,
      range_min: sc.rangeMin,
      range_max: sc.rangeMax,
      ranges,
      intensities: new Float32Array(0),
    });

    // Twist in base_link from the odometry step (what the wheels did since the last scan).
    let v = 0;
    let w = 0;
    if (this.lastOdom && s.stamp > this.lastOdom.stamp) {
      const dt = s.stamp - this.lastOdom.stamp;
      const p = this.lastOdom.pose;
      const c = Math.cos(p.theta);
      const sn = Math.sin(p.theta);
      const dx = s.odometry.x - p.x;
      const dy = s.odometry.y - p.y;
      v = (c * dx + sn * dy) / dt;
      w = Math.atan2(Math.sin(s.odometry.theta - p.theta), Math.cos(s.odometry.theta - p.theta)) / dt;
    }
    this.lastOdom = { stamp: s.stamp, pose: { ...s.odometry } };
    this.emit('odom', stamp, {
      header: { stamp, frame_id: FRAMES.odom },
      child_frame_id: FRAMES.base,
      pose: { pose: rosPose(s.odometry), covariance: ZERO_COV },
      twist: { twist: { linear: { x: v, y: 0, z: 0 }, angular: { x: 0, y: 0, z: w } }, covariance: ZERO_COV },
    });
    this.emit('tf', stamp, {
      transforms: [transform(stamp, FRAMES.map, FRAMES.odom, compose(s.pose, inverse(s.odometry))), transform(stamp, FRAMES.odom, FRAMES.base, s.odometry)],
    });
    this.emit('pose', stamp, { header: { stamp, frame_id: FRAMES.map }, pose: rosPose(s.pose) });
    if (s.truth) this.emit('truth', stamp, { header: { stamp, frame_id: FRAMES.map }, pose: rosPose(s.truth) });
    if (s.path && s.path.length > 0) {
      this.emit('plan', stamp, {
        header: { stamp, frame_id: FRAMES.map },
        poses: s.path.map((p) => ({ header: { stamp, frame_id: FRAMES.map }, pose: rosPose({ x: p.x, y: p.y, theta: 0 }) })),
      });
    }
    const goalKey = s.goal ? `${s.goal.x},${s.goal.y}` : null;
    if (s.goal && goalKey !== this.lastGoal) {
      this.emit('goal', stamp, { header: { stamp, frame_id: FRAMES.map }, pose: rosPose({ x: s.goal.x, y: s.goal.y, theta: 0 }) });
    }
    this.lastGoal = goalKey;
    const period = Math.max(this.gridPeriodS, this.lastGridBytes / this.gridBytesPerS);
    if (map && s.stamp - this.lastGridStamp >= period && map.version !== this.lastGridVersion) this.emitGrid(s.stamp, map);
    return this.queue;
  }

  private emitGrid(stampS: number, map: GridSource): void {
    const g = map.grid();
    this.lastGridStamp = stampS;
    this.lastGridVersion = map.version;
    this.lastGridBytes = g.data.length;
    const stamp = rosTime(stampS);
    this.emit('map', stamp, {
      header: { stamp, frame_id: FRAMES.map },
      info: { map_load_time: stamp, resolution: g.resolution, width: g.width, height: g.height, origin: rosPose({ x: g.originX, y: g.originY, theta: 0 }) },
      data: g.data,
    });
  }

  /** Writes the final map (if it changed since the last /map) and the file's summary and index. */
  async close(map?: GridSource): Promise<void> {
    if (this.closed) return;
    if (map && this.lastOdom && map.version !== this.lastGridVersion) this.emitGrid(this.lastOdom.stamp, map);
    this.closed = true;
    await this.queue;
    await this.mcap.end();
  }
}
