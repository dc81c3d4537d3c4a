controller:
  max_iterations: ten
