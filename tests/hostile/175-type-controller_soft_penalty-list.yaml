controller:
  soft_penalty: [1, 2]
