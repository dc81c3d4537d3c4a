# Start, obstacle centre and goal on one line: the untilted tangent halfplane is perpendicular to
# the line, the projection of the goal lands straight ahead on it, and the drone would stop in
# front of the obstacle. The seeded random tilt of the halfplane (controller.random_tilt) breaks
# the symmetry so the drone slides around.
name: aligned
duration: 30
start:
  position: [0.0, 0.0, 1.0]
goal:
  position: [10.0, 0