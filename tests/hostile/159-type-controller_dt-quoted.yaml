controller:
  dt: "1.5"
