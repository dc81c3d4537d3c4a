controller:
  stage1:
    horizon: 1.5
