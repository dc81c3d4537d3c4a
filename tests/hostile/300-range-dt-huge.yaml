controller:
  dt: 1e300
