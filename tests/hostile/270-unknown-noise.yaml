noise:
  velocity_std: 0.1
