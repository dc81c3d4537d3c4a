controller:
  weights:
    input: true
