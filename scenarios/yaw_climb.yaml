# The aggressive obstacle-free climb from (0, 0, 1) to (4, -3, 2) flown with the full 12-state
# model (controller.model: full): roll and pitch act together, so the Euler kinematics turn the
# vehicle about its vertical axis. The full model measures psi and regulates it to goal.yaw
# with the yaw torque (the paper model holds that torque at zero: |psi| reaches 0.078 rad here).
# The hover model alone cannot foresee the turn (|psi| 0.060 rad with
# controller.attitude_compensation: false); with the compensation its rotation is the rigid
# body's over each period and |psi| stays within 0.0064 rad (docs/model.md).
name: yaw_climb
duration: 20
start:
  position: [0.0, 0.0, 1.0]        # [m]
goal:
  position: [4.0, -3.0, 2.0]       # [m]
  yaw: 0.0                         # [rad]
controller:
  model: full
  attitude_compensation: true
