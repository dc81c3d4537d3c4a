forest:
  length: -10
