vehicle:
  arm_length: fast
