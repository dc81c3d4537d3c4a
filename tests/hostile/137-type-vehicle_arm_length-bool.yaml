vehicle:
  arm_length: true
