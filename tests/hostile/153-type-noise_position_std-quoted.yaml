noise:
  position_std: "1.5"
