goal:
  position: [a, b, c]
