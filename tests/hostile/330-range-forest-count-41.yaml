forest:
  count: [0, 41]
