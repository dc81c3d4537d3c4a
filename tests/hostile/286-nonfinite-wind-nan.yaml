wind:
  acceleration: [0, .nan, 0]
