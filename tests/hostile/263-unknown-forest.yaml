forest:
  enabeld: true
