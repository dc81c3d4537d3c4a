vehicle:
  mass: 1e999
