controller:
  max_iterations: 1.5
