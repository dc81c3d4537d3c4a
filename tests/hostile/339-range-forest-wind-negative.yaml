forest:
  wind: [-1, 1]
