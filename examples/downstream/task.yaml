# The task this robot stack runs, written by hand: the robot, the box, the arena and the
# target (SI units; poses in the world frame, the footprint in the robot's: axle centre,
# x forward). Fields as push_coordinator::scenario documents them.
pusher:
  bumper_x: 0.035
  bumper_width: 0.178
  footprint: [[-0.105, -0.089], [0.035, -0.089], [0.035, 0.089], [-0.105, 0.089]]
  limits: {v_max: 0.22, omega_max: 2.84, accel_max: 1.0, alpha_max: 5.0}
shape:
  square: 0.09
bounds: [-0.75, -1.0, 2.25, 1.5]
obstacles:
  - [[-0.75, -1.0], [2.25, -1.0], [2.25, -0.95], [-0.75, -0.95]]
  - [[-0.75, 1.45], [2.25, 1.45], [2.25, 1.5], [-0.75, 1.5]]
  - [[-0.75, -1.0], [-0.7, -1.0], [-0.7, 1.5], [-0.75, 1.5]]
  - [[2.2, -1.0], [2.25, -1.0], [2.25, 1.5], [2.2, 1.5]]
  - [[0.25, -0.95], [1.25, -0.95], [1.25, 0.25], [0.25, 0.25]]
  - [[0.25, 0.75], [1.25, 0.75], [1.25, 1.45], [0.25, 1.45]]
object: {x: -0.35, y: -0.5, theta: 0}
robot: {x: -0.5, y: -0.7, theta: 0}
target: {x: 1.9, y: 1.0}
coordinator:
  tick_period: 200 ms
  control_period: 0.1
