controller:
  weights:
    input: {a: 1}
