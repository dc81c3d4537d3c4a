wind:
  acceleration: [1, 2]
