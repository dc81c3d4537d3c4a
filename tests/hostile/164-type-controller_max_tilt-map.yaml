controller:
  max_tilt: {a: 1}
