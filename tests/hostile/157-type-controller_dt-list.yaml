controller:
  dt: [1, 2]
