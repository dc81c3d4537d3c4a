forest:
  wind: [0, .inf]
