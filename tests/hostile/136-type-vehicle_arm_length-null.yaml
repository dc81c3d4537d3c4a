vehicle:
  arm_length: null
