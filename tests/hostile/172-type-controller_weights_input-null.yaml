controller:
  weights:
    input: null
