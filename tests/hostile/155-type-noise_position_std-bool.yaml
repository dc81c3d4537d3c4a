noise:
  position_std: true
