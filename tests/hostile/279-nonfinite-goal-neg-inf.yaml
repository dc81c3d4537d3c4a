goal:
  position: [-.inf, 0, 1]
