goal:
  position: [1, 2]
