start:
  position: [1, 2]
