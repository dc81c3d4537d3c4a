# quadmpc scenario, fully resolved (every key; units and meaning in scenarios/README.md).
name: "random_forest"
seed: 1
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
  position: [10, 0.569643571926779, 1]
  tolerance: 0.05
  yaw: 0
obstacles:
  - {center: [5.629125985665281, -3.643261047408719], radius: 0.4797208454885832}
  - {center: [9.708903010007358, -3.7479253228791998], radius: 0.5414992362027058}
  - {center: [0.470996626640271, -2.19028450518942], radius: 0.5442190540337819}
  - {center: [7.764633426597628, 3.917981444861063], radius: 0.5604529551712039}
  - {center: [4.396847746878203, 4.768279412603681], radius: 0.30460525552874856}
  - {center: [0.5199472764811697, 3.537379998626191], radius: 0.41351408695304714}
  - {center: [6.742616082908684, 1.568680291742898], radius: 0.4722534147480095}
  - {center: [2.4640551753535633, -3.5824648166851647], radius: 0.4882646294509305}
  - {center: [2.357948668681049, -0.7190532362675475], radius: 0.5208798443147612}
  - {center: [7.842477192586267, -1.4598256688598434], radius: 0.4075522857031598}
  - {center: [3.1507124403900644, 2.5156170446398116], radius: 0.3054538048952409}
wind:
  model: constant
  acceleration: [-0.001884924413702775, 0.0008818454065839138, 0]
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
  model: paper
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
  design: decoupled
  kalman:
    gain: steady_state
    initial_wind_std: 1
    position_std: 0.001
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
  wind: [0, 2]
  speed: [0, 0]
