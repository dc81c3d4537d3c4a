vehicle:
  mass: -0.468
