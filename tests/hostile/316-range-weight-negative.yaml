controller:
  weights:
    velocity: -1
