noise:
  position_std: null
