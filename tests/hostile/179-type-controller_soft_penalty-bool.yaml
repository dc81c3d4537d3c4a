controller:
  soft_penalty: true
