forest:
  count: [1.5, 3]
