controller:
  dt: fast
