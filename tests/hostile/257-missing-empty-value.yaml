vehicle:
  mass:
