controller:
  soft_penalty: {a: 1}
