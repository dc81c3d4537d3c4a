forest:
  count: [5, 3]
