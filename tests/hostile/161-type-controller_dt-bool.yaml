controller:
  dt: true
