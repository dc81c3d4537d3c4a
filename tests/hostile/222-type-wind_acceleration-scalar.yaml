wind:
  acceleration: 1
