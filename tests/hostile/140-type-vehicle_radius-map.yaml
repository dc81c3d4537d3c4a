vehicle:
  radius: {a: 1}
