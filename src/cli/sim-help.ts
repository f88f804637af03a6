/** The usage of `rumbo sim`, both loops (each command module exports its HELP: src/cli/commands/sim.ts re-exports this). */
import { NARROW_FAMILY_NAMES } from '../scene/narrow.js';
import { SCENARIO_NAMES } from '../scene/scenarios.js';
import { FAULT_HELP } from './fault-options.js';

/** Both usages; in a module of its own so `rumbo help sim` needs neither implementation loaded. */
export const HELP = `usage: rumbo sim --scene <file|preset|scenario|map.yaml> [options]     (closed loop: SLAM + planner to the goal)
       rumbo sim --scene <file|preset|map.yaml> --commands cmds.json [options]  (open loop: wheel commands)

closed loop:
  --planner bug|grid (grid)  --slam seed|grid|oracle (grid)  --seed N (the scene's)  --max-seconds T (600)
  --scene      a preset (seed-floor, office, maze), a scenario (${SCENARIO_NAMES.join(', ')}),
               a generated narrow scene ${NARROW_FAMILY_NAMES.join('|')}[-045][:SEED] (passages of
               0.5–0.8 m, or 0.45 m with -045; gaps of 0.25 m in narrow-closed), a rumbo-scene .json, or a ROS map_server .yaml + its PGM: occupied cells become walls;
               start and goal come from --start/--goal, else they are picked in free space (the
               roomiest free spot of the largest open region, and the roomiest spot at least half
               its longest path away) and printed as the flags that reproduce them
  --start x,y,theta  --goal x,y   override the scene's (world frame: m, m, rad)
  --out result.json  the result (stdout if absent)
  --log run.clf      the run as a CARMEN log (ODOM, ROBOTLASER1, TRUEPOS)
  --mcap run.mcap    the run as MCAP for Foxglove (ROS 2 messages): /scan, /odom, /tf, /tf_static,
                     /map (at most once per simulated second, less often for a big map), /plan, /slam/pose, /ground_truth/pose, /goal
  --allow LIST       outcomes that also exit 0, e.g. --allow unreachable,timeout
  --motion-distortion, --no-motion-distortion
                     swept LDS scans (each beam from the pose at its own time, as the real sensor
                     measures them) on or off; default on with the scene's realistic LDS noise
  --quiet, -q        no progress line on stderr
  --faults P[,P…] and the per-fault flags below: what the robot reports (odometry, scans, stamps)
                     gets the faults of real hardware; the truth and the physics do not
  exit code: 0 reached, 3 unreachable, 4 timeout, 5 collision, 6 stopped, 7 disconnected,
             2 bad input or usage, 1 internal error

open loop:
  --commands cmds.json  [{"t": s, "left": m/s, "right": m/s}, ...], each held until the next
  --seed N  --max-seconds T (the last command's t)  --start x,y,theta  --out  --log
  --motion-distortion, --no-motion-distortion (as above)
  --allow collision  --quiet, -q
  exit code: 0 ran to the end, 5 collision (0 with --allow collision), 2 bad input

closed-loop ${FAULT_HELP}

Progress (simulated seconds of --max-seconds, rate, time left) goes to stderr.`;
