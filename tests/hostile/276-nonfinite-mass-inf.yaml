vehicle:
  mass: .inf
