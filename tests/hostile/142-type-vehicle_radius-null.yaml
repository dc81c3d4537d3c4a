vehicle:
  radius: null
