wind:
  acceleration: [[1], [2], [3]]
