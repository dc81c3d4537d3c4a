controller:
  max_iterations: 0
