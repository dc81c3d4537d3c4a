controller:
  dt: 0
