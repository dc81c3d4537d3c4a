controller:
  stage2:
    horizon: ten
