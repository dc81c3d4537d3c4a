controller:
  stage1:
    horizon: 99999999999
