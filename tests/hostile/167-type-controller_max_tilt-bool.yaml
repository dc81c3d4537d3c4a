controller:
  max_tilt: true
