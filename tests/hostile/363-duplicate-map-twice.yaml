controller:
  dt: 0.1
controller:
  dt: 0.2
