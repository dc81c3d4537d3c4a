vehicle:
  mass: -.inf
