controller:
  random_tilt: 0.6
