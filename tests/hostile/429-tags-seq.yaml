goal:
  position: !!seq [1, 2, 3]
