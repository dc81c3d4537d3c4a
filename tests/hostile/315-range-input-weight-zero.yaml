controller:
  weights:
    input: 0
