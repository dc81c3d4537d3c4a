# The random forest of seed 1 (scenarios/random_forest.yaml) with the paper's noise, flown by the
# nonlinear MPC (controller.type: nmpc; docs/model.md, "Nonlinear MPC"): the same observer design,
# horizons, weights and halfplanes as the linear MPC, the 12-state rigid body as the prediction
# model, one Gauss-Newton QP per control period. Compare with the linear MPC:
#   scenarios/sweeps/compare_mpc_nmpc.sh
name: nmpc_forest
seed: 1
duration: 30
noise:
  position_std: 0.05      # [m]
  other_std: 0.001        # [m/s, rad, rad/s]
observer:
  design: decoupled
controller:
  type: nmpc
  model: full
forest:
  enabled: true
  count: [6, 12]          # cylinders
  radius: [0.3, 0.6]      # [m]
  spacing: 0.5            # [m] between inflated cylinders
  corridor_width: 1.0     # [m]
  corridor_segments: 4
  corridor_lateral: 1.5   # [m]
  length: 10              # [m] start (0, 0), goal (10, y)
  width: 10               # [m]
  goal_y: [-1.5, 1.5]     # [m]
  altitude: 1             # [m]
  endpoint_clearance: 1.0 # [m]
  wind: [0, 2]            # [m/s^2] horizontal, random direction
