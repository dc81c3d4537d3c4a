vehicle :
  mass: 1
  wings: 2
