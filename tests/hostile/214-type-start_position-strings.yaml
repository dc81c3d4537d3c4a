start:
  position: [a, b, c]
