controller:
  stage2:
    horizon: 0x10
