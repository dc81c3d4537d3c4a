start:
  position: 1
