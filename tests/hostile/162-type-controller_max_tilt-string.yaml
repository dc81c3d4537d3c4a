controller:
  max_tilt: fast
