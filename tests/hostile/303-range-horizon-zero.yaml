controller:
  stage1:
    horizon: 0
