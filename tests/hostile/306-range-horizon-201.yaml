controller:
  stage1:
    horizon: 201
