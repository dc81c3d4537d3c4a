goal:
  tolerance: true
