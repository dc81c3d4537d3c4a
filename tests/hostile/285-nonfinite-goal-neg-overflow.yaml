goal:
  position: [-1e400, 0, 1]
