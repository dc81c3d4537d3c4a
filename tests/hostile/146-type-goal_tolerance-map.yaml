goal:
  tolerance: {a: 1}
