/**
 * The ROS 2 message definitions rumbo's MCAP files carry, as `ros2msg` schema text (the
 * .msg of the type, then each dependency after a line of 80 '=' and `MSG: pkg/Type`, as
 * rosbag2 writes them), and a CDR writer for each built from the same text. These are the
 * standard ROS 2 interfaces (comments and constants left out), so Foxglove, RViz via
 * `ros2 bag play` and any MCAP reader with a ROS 2 decoder show them with no plugin.
 */
import { parse } from '@foxglove/rosmsg';
import { MessageWriter } from '@foxglove/rosmsg2-serialization';

const MSGS: Record<string, string> = {
  'builtin_interfaces/Time': 'int32 sec\nuint32 nanosec',
  'std_msgs/Header': 'builtin_interfaces/Time stamp\nstring frame_id',
  'geometry_msgs/Point': 'float64 x\nfloat64 y\nfloat64 z',
  'geometry_msgs/Vector3': 'float64 x\nfloat64 y\nfloat64 z',
  'geometry_msgs/Quaternion': 'float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1',
  'geometry_msgs/Pose': 'geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation',
  'geometry_msgs/PoseStamped': 'std_msgs/Header header\ngeometry_msgs/Pose pose',
  'geometry_msgs/PoseWithCovariance': 'geometry_msgs/Pose pose\nfloat64[36] covariance',
  'geometry_msgs/Twist': 'geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular',
  'geometry_msgs/TwistWithCovariance': 'geometry_msgs/Twist twist\nfloat64[36] covariance',
  'geometry_msgs/Transform': 'geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation',
  'geometry_msgs/TransformStamped': 'std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform',
  'tf2_msgs/TFMessage': 'geometry_msgs/TransformStamped[] transforms',
  'sensor_msgs/LaserScan': [
    'std_msgs/Header header',
    'float32 angle_min',
    'float32 angle_max',
    'float32 angle_increment',
    'float32 time_increment',
    'float32 scan_time',
    'float32 range_min',
    'float32 range_max',
    'float32[] ranges',
    'float32[] intensities',
  ].join('\n'),
  'nav_msgs/Odometry': 'std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist',
  'nav_msgs/MapMetaData': 'builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose origin',
  'nav_msgs/OccupancyGrid': 'std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data',
  'nav_msgs/Path': 'std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses',
};

export type Ros2Type =
  | 'sensor_msgs/LaserScan'
  | 'nav_msgs/Odometry'
  | 'tf2_msgs/TFMessage'
  | 'nav_msgs/OccupancyGrid'
  | 'nav_msgs/Path'
  | 'geometry_msgs/PoseStamped';

const SEPARATOR = '='.repeat(80);

/** The type's dependencies, depth first, each once (the order rosbag2 writes them in). */
function dependencies(type: string, seen: Set<string>, out: string[]): void {
  for (const line of MSGS[type]!.split('\n')) {
    const t = line.split(' ')[0]!.replace(/\[\d*\]$/, '');
    if (t.includes('/') && !seen.has(t)) {
      seen.add(t);
      out.push(t);
      dependencies(t, seen, out);
    }
  }
}

/** The `ros2msg` schema text of `type`. */
export function ros2SchemaText(type: Ros2Type): string {
  const deps: string[] = [];
  dependencies(type, new Set([type]), deps);
  return [MSGS[type]!, ...deps.map((d) => `${SEPARATOR}\nMSG: ${d}\n${MSGS[d]!}`)].join('\n');
}

/** Schema name as rosbag2 writes it: `sensor_msgs/msg/LaserScan`. */
export function ros2SchemaName(type: Ros2Type): string {
  const [pkg, name] = type.split('/');
  return `${pkg}/msg/${name}`;
}

export function ros2Definitions(type: Ros2Type): ReturnType<typeof parse> {
  return parse(ros2SchemaText(type), { ros2: true });
}

export function ros2Writer(type: Ros2Type): MessageWriter {
  return new MessageWriter(ros2Definitions(type));
}
