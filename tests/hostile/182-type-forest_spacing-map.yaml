forest:
  spacing: {a: 1}
