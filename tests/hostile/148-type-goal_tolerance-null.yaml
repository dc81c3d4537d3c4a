goal:
  tolerance: null
