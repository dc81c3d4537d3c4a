controller:
  soft_penalty: fast
