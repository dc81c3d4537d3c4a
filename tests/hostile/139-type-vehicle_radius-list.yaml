vehicle:
  radius: [1, 2]
