controller:
  soft_penalty: null
