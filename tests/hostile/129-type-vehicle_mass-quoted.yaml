vehicle:
  mass: "1.5"
