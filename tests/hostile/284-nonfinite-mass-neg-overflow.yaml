vehicle:
  mass: -1e400
