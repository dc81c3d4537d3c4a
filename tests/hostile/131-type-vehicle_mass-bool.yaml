vehicle:
  mass: true
