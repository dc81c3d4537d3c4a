controller:
  stage1:
    horizn: 5
