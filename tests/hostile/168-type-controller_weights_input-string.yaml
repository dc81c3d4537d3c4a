controller:
  weights:
    input: fast
