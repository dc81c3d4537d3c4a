goal:
  position: [.nan, 0, 1]
