duration:
  value: 3
