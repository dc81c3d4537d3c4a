controller:
  stage2:
    horizon: 1e3
