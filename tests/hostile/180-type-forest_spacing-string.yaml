forest:
  spacing: fast
