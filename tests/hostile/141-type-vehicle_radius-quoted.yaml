vehicle:
  radius: "1.5"
