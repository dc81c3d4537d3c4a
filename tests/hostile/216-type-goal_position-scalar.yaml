goal:
  position: 1
