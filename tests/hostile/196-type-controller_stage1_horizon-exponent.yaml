controller:
  stage1:
    horizon: 1e3
