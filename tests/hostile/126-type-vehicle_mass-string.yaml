vehicle:
  mass: fast
