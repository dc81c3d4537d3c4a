start:
  position: [1, 2, 3, 4]
