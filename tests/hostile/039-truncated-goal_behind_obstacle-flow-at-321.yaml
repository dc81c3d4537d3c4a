# The goal sits just behind a cylinder, seen from the start: the drone must go around it and
# settle close to its surface, where the frozen stage-2 halfplane and the terminal set are tight.
name: goal_behind_obstacle
duration: 30
start:
  position: [0.0, 0.5, 1.0]
goal:
  position: [8.4, 0.0, 1.0]
obstacles:
  - {cente