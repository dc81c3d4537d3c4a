controller:
  dt: null
