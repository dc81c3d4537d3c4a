forest:
  count: 5
