forest:
  spacing: true
