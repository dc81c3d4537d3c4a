controller:
  stage2:
    horizon: -5
