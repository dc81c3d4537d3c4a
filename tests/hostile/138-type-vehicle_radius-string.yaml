vehicle:
  radius: fast
