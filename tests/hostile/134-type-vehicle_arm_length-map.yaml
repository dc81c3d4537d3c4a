vehicle:
  arm_length: {a: 1}
