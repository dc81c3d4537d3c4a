# The aggressive obstacle-free climb from (0, 0, 1) to (4, -3, 2) flown with the full 12-state
# model (controller.model: full): roll and pitch act together, so the Euler kinematics turn the
# vehicle about its vertical axis; the full model measures psi and regulates it to goal.yaw with
# the yaw torque, which the paper model holds at zero (with paper, |psi| reaches 0.078 rad here).
name: yaw_climb
duration: 20
start:
  position: [0.0, 0.0, 1.0]        # [m]
goal:
  position: [4.0, -3.0, 2.0]       # [m]
  yaw: 0.0                         # [rad]
controller:
  model: full
