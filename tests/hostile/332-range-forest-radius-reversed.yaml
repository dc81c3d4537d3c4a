forest:
  radius: [0.5, 0.2]
