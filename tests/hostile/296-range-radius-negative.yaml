vehicle:
  radius: -0.3
