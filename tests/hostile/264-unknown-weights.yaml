controller:
  weights:
    q: 1
