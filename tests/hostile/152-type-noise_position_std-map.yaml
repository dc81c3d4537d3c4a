noise:
  position_std: {a: 1}
