# A cross wind of 9 m/s^2 flown by the nonlinear MPC (controller.type: nmpc, real-time iteration;
# docs/model.md, "Nonlinear MPC"). Holding it needs a roll of atan(9 / 9.81) = 0.74 rad, within
# max_tilt; the linear model's trim is 9 / 9.81 = 0.92 rad, beyond it, and the linear MPC loses
# the vehicle here (quadmpc run scenarios/nmpc_cross_wind.yaml --set controller.type=mpc
# --set controller.tilt_compensation=true: goal not reached, 25 solver failures).
# The nonlinear MPC's observer predicts with the rigid body, so its wind estimate converges to the
# true wind and the goal is held without offset.
name: nmpc_cross_wind
duration: 20
start:
  position: [0.0, 0.0, 1.0]        # [m]
goal:
  position: [5.0, 2.0, 1.5]        # [m]
wind:
  acceleration: [0.0, 9.0, 0.0]    # [m/s^2]
controller:
  type: nmpc
  model: full
  max_tilt: 0.9                    # [rad]
