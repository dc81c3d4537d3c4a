controller:
  tilt_compensation: 1
