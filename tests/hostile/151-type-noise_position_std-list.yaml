noise:
  position_std: [1, 2]
