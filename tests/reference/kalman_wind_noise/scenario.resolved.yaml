# quadmpc scenario, fully resolved (every key; units and meaning in scenarios/README.md).
name: "kalman_wind_noise"
seed: 7
duration: 10
gravity: 9.81
vehicle:
  mass: 0.468
  arm_length: 0.225
  inertia: [0.004856, 0.004856, 0.008801]
  yaw_moment_coefficient: 0.0383
  radius: 0.3
start:
  position: [0, 0, 1]
goal:
  position: [10, 0, 1]
  tolerance: 0.05
  yaw: 0
obstacles:
  - {center: [2.5, 0.4], radius: 0.5}
  - {center: [3.6, -2.8], radius: 0.4}
  - {center: [5, 2.6], radius: 0.4}
  - {center: [6.3, -0.6], radius: 0.6}
  - {center: [8.4, 1.9], radius: 0.3}
  - {center: [9, -2.9], radius: 0.5}
wind:
  model: constant
  acceleration: [0.6, -0.5, 0.1]
  gusts:
    amplitude: 1
    duration: 2
    interval: 5
  dryden:
    intensity: [0.5, 0.5, 0.25]
    length_scale: [23, 23, 3]
    airspeed: 2
    drag_coefficient: 0.53
noise:
  position_std: 0.05
  other_std: 0.001
plant:
  substeps: 10
  vehicle:
    mass: 0.468
    arm_length: 0.225
    inertia: [0.004856, 0.004856, 0.008801]
    yaw_moment_coefficient: 0.0383
  rotor_time_constant: 0
  rotor_force_std: 0
controller:
  type: mpc
  model: full
  dt: 0.1
  discretization: zoh
  solver: riccati
  stage1:
    horizon: 10
  stage2:
    horizon: 30
    terminal_level: 0.01
  weights:
    position_xy: 1
    position_z: 1
    velocity: 1
    angle: 1
    angular_rate: 1
    yaw: 1000
    yaw_rate: 1
    input: 0.02
  max_tilt: 0.5
  obstacle_margin: 0.1
  random_tilt: 0.05
  soft_penalty: 1000
  stage2_switch_margin: 0.05
  predict_obstacles: true
  max_iterations: 100
  tilt_compensation: true
  attitude_compensation: true
  nmpc:
    solver: rti
    substeps: 2
    iterations: 1
  fault_injection:
    fraction: 0
    mode: mixed
observer:
  type: luenberger
  eigenvalues: [-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3, 0.3, 0.6, 0.6, -0.05, -0.05, -0.05]
  design: kalman
  kalman:
    gain: time_varying
    initial_wind_std: 1
    position_std: 1e-04
    state_std: 0.001
    wind_rate: 0.05
forest:
  enabled: false
  count: [6, 12]
  radius: [0.3, 0.6]
  spacing: 0.5
  corridor_width: 1
  corridor_segments: 4
  corridor_lateral: 1.5
  length: 10
  width: 10
  goal_y: [-1.5, 1.5]
  altitude: 1
  endpoint_clearance: 1
  wind: [0, 0]
  speed: [0, 0]
