controller:
  dt: {a: 1}
