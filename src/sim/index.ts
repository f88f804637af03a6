/** The simulator (DESIGN.md src/sim): world, LDS, kinematics, noise, Simulator, SimRobot. */
export * from './world.js';
export * from './lidar.js';
export * from './odometry-noise.js';
export * from './simulator.js';
export * from './sim-robot.js';
export * from './reachable.js';
