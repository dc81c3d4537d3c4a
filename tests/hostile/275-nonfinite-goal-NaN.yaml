goal:
  position: [.NaN, 0, 1]
