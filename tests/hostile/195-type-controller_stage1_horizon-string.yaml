controller:
  stage1:
    horizon: ten
