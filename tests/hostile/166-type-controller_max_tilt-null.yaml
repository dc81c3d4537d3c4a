controller:
  max_tilt: null
