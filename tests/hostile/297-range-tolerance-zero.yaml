goal:
  tolerance: 0
