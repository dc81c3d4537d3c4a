# Two cylinders cross the straight line from the start to the goal, one from each side, at
# 0.4 m/s (the vehicle flies at up to about 5 m/s in the open). The planner predicts each
# cylinder's centre at every stage of the horizon, so the vehicle slows down and passes behind
# the first and ahead of the second (docs/model.md, "Moving obstacles").
#   quadmpc run scenarios/moving_crossing.yaml --out runs/crossing
#   scripts/plot runs/crossing --animate
name: moving_crossing
duration: 30
start:
  position: [0.0, 0.0, 1.0]
goal:
  position: [12.0, 0.0, 1.0]
obstacles:
  - {center: [6.0, -1.2], radius: 0.6, velocity: [0.0, 0.4]}    # [m], [m], [m/s]
  - {center: [9.0, 2.0], radius: 0.5, velocity: [0.0, -0.4]}
