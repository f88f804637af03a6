import { describe, expect, it } from 'vitest';
import { TempBuffer } from '@mcap/core';
import { RunMcapWriter, stepOfFrame } from '../../../src/io/mcap/run-writer.js';
import { runMission } from '../../../src/pilot/mission.js';
import type { PilotFrame } from '../../../src/pilot/frame.js';
import type { OccupancyGrid } from '../../../src/core/types.js';
import { getPreset } from '../../../src/scene/presets.js';
import { compose } from '../../../src/core/pose.js';
import { readMcap } from './mcap-reader.js';

type Msg = Record<string, any>; // eslint-disable-line @typescript-eslint/no-explicit-any

const yaw = (q: Msg): number => Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
const seconds = (t: Msg): number => t.sec + t.nanosec / 1e9;

describe('MCAP export of a simulated mission', async () => {
  // A 30 s grid-SLAM mission on the seed floor, written in memory as the app will.
  const sink = new TempBuffer();
  const writer = await RunMcapWriter.create(sink, { metadata: { scene: 'seed-floor' } });
  const frames: PilotFrame[] = [];
  let lastGrid: OccupancyGrid | null = null;
  let lastMap: { version: number; grid(): OccupancyGrid } | null = null;
  const result = await runMission(getPreset('seed-floor')!, {
    planner: 'grid',
    slam: 'grid',
    seed: 3,
    maxSeconds: 30,
    skipShortest: true,
    onStep: (f, map) => {
      frames.push(f);
      lastMap = map;
      void writer.step(stepOfFrame(f), map);
    },
  });
  await writer.close(lastMap ?? undefined);
  lastGrid = lastMap!.grid();
  const file = readMcap(sink.get());
  const on = (topic: string) => file.messages.filter((m) => m.topic === topic).map((m) => ({ ...m, msg: m.msg as Msg }));

  it('is a complete, indexed ROS 2 MCAP file with the standard schemas', () => {
    expect(file.complete).toBe(true);
    expect(file.header.profile).toBe('ros2');
    expect(Object.fromEntries([...file.channels].map(([t, c]) => [t, c.schema]))).toEqual({
      '/scan': 'sensor_msgs/msg/LaserScan',
      '/odom': 'nav_msgs/msg/Odometry',
      '/tf': 'tf2_msgs/msg/TFMessage',
      '/tf_static': 'tf2_msgs/msg/TFMessage',
      '/map': 'nav_msgs/msg/OccupancyGrid',
      '/plan': 'nav_msgs/msg/Path',
      '/slam/pose': 'geometry_msgs/msg/PoseStamped',
      '/ground_truth/pose': 'geometry_msgs/msg/PoseStamped',
      '/goal': 'geometry_msgs/msg/PoseStamped',
    });
    for (const c of file.channels.values()) expect([c.schemaEncoding, c.messageEncoding]).toEqual(['ros2msg', 'cdr']);
    expect(file.channels.get('/tf_static')!.metadata.get('offered_qos_profiles')).toMatch(/durability: 1/);
    expect(file.metadata.get('rumbo')?.get('scene')).toBe('seed-floor');
  });

  it('has one scan, odometry, tf, estimate and true pose per step, and the map about once a second', () => {
    const n = frames.length;
    expect(n).toBe(result.steps);
    expect(n).toBeGreaterThan(100);
    for (const t of ['/scan', '/odom', '/tf', '/slam/pose', '/ground_truth/pose']) expect(on(t), t).toHaveLength(n);
    expect(on('/tf_static')).toHaveLength(1);
    expect(on('/goal')).toHaveLength(1);
    expect(on('/plan').length).toBe(frames.filter((f) => f.path && f.path.length > 0).length);
    const maps = on('/map');
    const span = frames[n - 1]!.scan.stamp - frames[0]!.scan.stamp;
    expect(maps.length).toBeGreaterThanOrEqual(Math.floor(span / 2));
    expect(maps.length).toBeLessThanOrEqual(Math.ceil(span) + 2);
    // Sequence numbers count up per topic.
    expect(on('/scan').map((m) => m.sequence)).toEqual([...Array(n).keys()]);
  });

  it('is in time order, and log times are the scan stamps', () => {
    for (let i = 1; i < file.messages.length; i++) expect(file.messages[i]!.logTime >= file.messages[i - 1]!.logTime).toBe(true);
    const scans = on('/scan');
    scans.forEach((m, i) => {
      expect(Number(m.logTime) / 1e9).toBeCloseTo(frames[i]!.scan.stamp, 6);
    });
  });

  it('says when each beam was measured, as LaserScan does: the header at the first beam, then time_increment', () => {
    // The seed floor's realistic LDS spins while the robot moves: 5 Hz, 360 beams.
    const scans = on('/scan');
    scans.forEach((m, i) => {
      const s = frames[i]!.scan;
      expect(s.timeIncrement).toBeCloseTo(0.2 / 360, 12);
      expect(m.msg.time_increment).toBeCloseTo(s.timeIncrement!, 9);
      expect(m.msg.scan_time).toBeCloseTo(0.2, 6);
      // The last beam, 359 increments after the header's, is the scan's stamp.
      expect(seconds(m.msg.header.stamp) + 359 * m.msg.time_increment).toBeCloseTo(s.stamp, 6);
    });
  });

  it('decodes to the frames that were written', () => {
    const k = Math.floor(frames.length / 2);
    const f = frames[k]!;
    const scan = on('/scan')[k]!.msg;
    expect(scan.header.frame_id).toBe('laser');
    expect(scan.ranges).toHaveLength(f.scan.ranges.length);
    expect(scan.angle_increment).toBeCloseTo(f.scan.angleIncrement, 6);
    for (let i = 0; i < f.scan.ranges.length; i++) {
      const r = f.scan.ranges[i]!;
      if (Number.isNaN(r)) expect(scan.ranges[i]).toBe(Infinity);
      else expect(scan.ranges[i]).toBeCloseTo(r, 5);
    }
    // map → odom ⊕ odom → base_link is the SLAM estimate.
    const [mo, ob] = on('/tf')[k]!.msg.transforms as Msg[];
    expect([mo!.header.frame_id, mo!.child_frame_id, ob!.header.frame_id, ob!.child_frame_id]).toEqual(['map', 'odom', 'odom', 'base_link']);
    const p = compose(
      { x: mo!.transform.translation.x, y: mo!.transform.translation.y, theta: yaw(mo!.transform.rotation) },
      { x: ob!.transform.translation.x, y: ob!.transform.translation.y, theta: yaw(ob!.transform.rotation) },
    );
    expect(p.x).toBeCloseTo(f.pose.x, 6);
    expect(p.y).toBeCloseTo(f.pose.y, 6);
    expect(Math.cos(p.theta - f.pose.theta)).toBeCloseTo(1, 9);
    const odom = on('/odom')[k]!.msg;
    expect([odom.header.frame_id, odom.child_frame_id]).toEqual(['odom', 'base_link']);
    expect(odom.pose.pose.position.x).toBeCloseTo(f.odometry.x, 9);
    const truth = on('/ground_truth/pose')[k]!.msg;
    expect(truth.pose.position.y).toBeCloseTo(f.truth!.y, 9);
    expect(yaw(truth.pose.orientation)).toBeCloseTo(f.truth!.theta, 9);
    const st = on('/tf_static')[0]!.msg.transforms[0] as Msg;
    expect([st.header.frame_id, st.child_frame_id]).toEqual(['base_link', 'laser']);
    // The last map is the SLAM's final grid, cell for cell.
    const maps = on('/map');
    const last = maps[maps.length - 1]!.msg;
    expect([last.info.width, last.info.height]).toEqual([lastGrid!.width, lastGrid!.height]);
    expect(last.info.resolution).toBeCloseTo(lastGrid!.resolution, 6);
    expect(last.info.origin.position.x).toBeCloseTo(lastGrid!.originX, 6);
    expect(Array.from(last.data as Int8Array)).toEqual(Array.from(lastGrid!.data));
    // The map grows: the last has more known cells than the first.
    const known = (m: Msg): number => (m.data as Int8Array).filter((v) => v >= 0).length;
    expect(known(last)).toBeGreaterThan(known(maps[0]!.msg));
    const plan = on('/plan').find(() => true)!.msg;
    expect(plan.header.frame_id).toBe('map');
    expect(plan.poses.length).toBeGreaterThan(1);
  });
});

describe('MCAP map rate', () => {
  it('sends a big map less often: at most 64 kB of map per second of run time', async () => {
    const sink = new TempBuffer();
    const w = await RunMcapWriter.create(sink);
    let version = 0;
    let reads = 0;
    const big = { resolution: 0.05, originX: 0, originY: 0, width: 800, height: 800, data: new Int8Array(800 * 800) };
    const map = { get version() { return version; }, grid: () => (reads++, big) };
    const scan = { stamp: 0, angleMin: 0, angleIncrement: 0.1, rangeMin: 0.1, rangeMax: 6, ranges: new Float32Array(4) };
    // 60 s at 5 Hz, the map changing every scan.
    for (let k = 0; k < 300; k++) {
      version++;
      void w.step({ stamp: k * 0.2, scan: { ...scan, stamp: k * 0.2 }, odometry: { x: 0, y: 0, theta: 0 }, pose: { x: 0, y: 0, theta: 0 } }, map);
    }
    await w.close(map);
    const maps = readMcap(sink.get()).messages.filter((m) => m.topic === '/map');
    // 640 kB a map at 64 kB/s: one every 10 s → t = 0, 10, …, 50, plus the final map.
    expect(maps.map((m) => Number(m.logTime) / 1e9)).toEqual([0, 10, 20, 30, 40, 50, 59.8]);
    expect(reads).toBe(7); // grid() is read only when a map is written
  });
});
