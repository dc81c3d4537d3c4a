vehicle:
  mas: 1
