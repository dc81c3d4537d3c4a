controller:
  max_iterations: 0x10
