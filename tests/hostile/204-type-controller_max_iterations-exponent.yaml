controller:
  max_iterations: 1e3
