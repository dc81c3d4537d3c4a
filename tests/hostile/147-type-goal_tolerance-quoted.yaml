goal:
  tolerance: "1.5"
