vehicle:
  radius: true
