vehicle:
  mass: .NaN
