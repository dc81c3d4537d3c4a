start:
  position: [[1], [2], [3]]
