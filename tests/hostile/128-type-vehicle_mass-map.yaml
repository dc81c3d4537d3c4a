vehicle:
  mass: {a: 1}
