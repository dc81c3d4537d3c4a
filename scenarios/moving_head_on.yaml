# A cylinder comes head-on along the straight line from the goal to the start at 0.4 m/s: the
# drone, its centre and the goal are aligned, and only the random tilt of the halfplane breaks
# the symmetry; the vehicle steps aside, lets it pass and flies on (docs/model.md, "Moving
# obstacles"). The cylinder passes over the start later, which is allowed: the start and the goal
# are checked at t = 0.
name: moving_head_on
duration: 30
start:
  position: [0.0, 0.0, 1.0]
goal:
  position: [12.0, 0.0, 1.0]
obstacles:
  - {center: [8.0, 0.0], radius: 0.5, velocity: [-0.4, 0.0]}    # [m], [m], [m/s]
