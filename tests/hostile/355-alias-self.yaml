vehicle: &v
  mass: *v
