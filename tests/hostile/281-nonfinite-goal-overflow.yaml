goal:
  position: [1e999, 0, 1]
