controller:
  stage2:
    horizon: 1.5
