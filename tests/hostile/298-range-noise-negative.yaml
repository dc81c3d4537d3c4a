noise:
  position_std: -0.05
