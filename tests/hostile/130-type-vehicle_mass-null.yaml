vehicle:
  mass: null
