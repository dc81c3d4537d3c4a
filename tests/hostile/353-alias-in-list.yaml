goal:
  position: &p [1, 2, 3]
start:
  position: *p
