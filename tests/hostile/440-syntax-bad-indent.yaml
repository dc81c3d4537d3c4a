vehicle:
    mass: 1
  radius: 0.3
