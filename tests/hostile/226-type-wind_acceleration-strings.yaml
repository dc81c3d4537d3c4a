wind:
  acceleration: [a, b, c]
