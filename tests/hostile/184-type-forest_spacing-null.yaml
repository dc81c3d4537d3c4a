forest:
  spacing: null
