controller:
  weights:
    input: "1.5"
