controller:
  weights:
    input: [1, 2]
