vehicle:
  mass: .nan
