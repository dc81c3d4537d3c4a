goal:
  position: [1e-999, 0, 1]
