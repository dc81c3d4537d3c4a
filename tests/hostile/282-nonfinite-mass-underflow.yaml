vehicle:
  mass: 1e-999
