noise:
  position_std: fast
