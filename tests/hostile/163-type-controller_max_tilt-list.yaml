controller:
  max_tilt: [1, 2]
