goal:
  tolerance: fast
