vehicle:
  mass: [1, 2]
