forest:
  spacing: [1, 2]
