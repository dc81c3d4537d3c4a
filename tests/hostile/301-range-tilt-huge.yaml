controller:
  max_tilt: 2
