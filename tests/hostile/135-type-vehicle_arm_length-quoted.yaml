vehicle:
  arm_length: "1.5"
