# Offset-free tracking: a strong constant wind in all three axes, no noise, no obstacles.
# The target selector tilts the vehicle against the estimated wind (theta_r = -a_x/g,
# phi_r = a_y/g) so the position settles on the goal with no steady offset.
name: constant_wind
duration: 20
goal:
  position: [5.0, 2.0, 1.5]        # [m]
wind:
  acceleration: [1.0, -0