forest:
  radius: [0, 1]
