goal:
  tolerance: [1, 2]
